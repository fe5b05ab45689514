#pragma once
// CPU reference of the face tracker's new kernel (glsl/facetrack/correspondences.comp), in double:
// the projective correspondences. The tracker's other passes are the face fit's, whose reference
// is compute/facefit/facefit_reference.h (with the tracker's FitLayout).
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "compute/facefit/facefit_reference.h"
#include "engine/util/camera.h"

namespace headon::facetrack::reference {

struct ProjectiveRule {
    double max_distance_m = 0.01, min_normal_cos = 0.7, min_facing_cos = 0.1;
    double point_weight = 0, plane_weight = 0;  // kernel units (per m²)
    double robust_scale_m = 0;                  // Cauchy scale; 0: off
};

// `surface`: one (depth, normal) record per pixel of `camera` (depth 0: none), as the depth
// pyramid's surface records; positions and normals: the model's render vertices in model space.
std::vector<facefit::reference::Constraint> projective_correspondences(
    const glm::dmat4& pose, std::span<const glm::dvec3> positions, std::span<const glm::dvec3> normals,
    std::span<const uint32_t> constraint_vertices, uint32_t dense_count,
    std::span<const facefit::reference::Constraint> landmarks, std::span<const glm::dvec4> surface,
    const Intrinsics& camera, const ProjectiveRule& rule);

}  // namespace headon::facetrack::reference
