#pragma once
// The angle of a rotation, one formula for every error metric. atan2(|2 sinθ·axis|, 2 cosθ) from the
// antisymmetric part and the trace, instead of acos((tr − 1)/2): acos loses half the digits near 0,
// where tracking errors live, and is undefined for float matrices whose trace rounds past 3.
#include <cmath>
#include <numbers>

#include <glm/ext/matrix_double3x3.hpp>
#include <glm/ext/matrix_double4x4.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace headon {

// Angle in [0, π] of a (nearly) orthonormal rotation matrix.
inline double rotation_angle_rad(const glm::dmat3& r) {
    const double sin2 = glm::length(glm::dvec3(r[1][2] - r[2][1], r[2][0] - r[0][2], r[0][1] - r[1][0]));
    const double cos2 = r[0][0] + r[1][1] + r[2][2] - 1.0;
    return std::atan2(sin2, cos2);
}

inline double rotation_angle_deg(const glm::dmat3& r) { return rotation_angle_rad(r) * 180.0 / std::numbers::pi; }

// The rotation part of a rigid 4×4 transform.
inline double rotation_angle_deg(const glm::dmat4& m) { return rotation_angle_deg(glm::dmat3(m)); }

// Angle of the rotation that takes the rotation of `a` to that of `b` (aᵀb).
inline double rotation_between_deg(const glm::dmat4& a, const glm::dmat4& b) {
    return rotation_angle_deg(glm::transpose(glm::dmat3(a)) * glm::dmat3(b));
}

}  // namespace headon
