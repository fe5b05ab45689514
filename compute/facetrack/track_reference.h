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

// RGB-only mode's kernel (glsl/facetrack/landmarks_2d.comp): one landmark record per constraint,
// its model vertex constraint_vertices[first_vertex + i]. Point landmarks: target 0, weights
// (W, −W) along the ray through the pixel; contour landmarks: plane weight W on the plane through
// the camera centre holding the ray and the tangent. W = weight · robust · fx·fy / z².
struct Landmark2d {
    glm::dvec2 pixel{0.0};
    double weight = 0;
    bool contour = false;
    glm::dvec2 tangent{0.0};
};
std::vector<facefit::reference::Constraint> landmark_2d_constraints(
    const glm::dmat4& pose, std::span<const glm::dvec3> positions, std::span<const uint32_t> constraint_vertices,
    uint32_t first_vertex, std::span<const Landmark2d> landmarks, const Intrinsics& camera, double robust_scale_px,
    double min_depth_m);

// RGB-only mode's photometric kernel (glsl/facetrack/photometric.comp): per photometric vertex i
// (its vertex constraint_vertices[first_vertex + 3i]) and channel c, with the frame sampled
// bilinearly where the pose projects it: r = C_c − I_c, n = −(∂I_c/∂x ∂u/∂p + ∂I_c/∂y ∂v/∂p); no
// constraint where the appearance's visibility is 0, the sample falls outside or |n| < min_gradient;
// else normal n/|n| with weight W·|n|² (W = visibility · weight · Cauchy(r)) and target p − (r/|n|²) n.
struct PhotometricRule {
    double weight = 0, robust_scale = 0, min_gradient = 0;
};
std::vector<facefit::reference::Constraint> photometric_constraints(
    const glm::dmat4& pose, std::span<const glm::dvec3> positions, std::span<const uint32_t> constraint_vertices,
    uint32_t first_vertex, std::span<const glm::dvec4> appearance, const std::vector<glm::vec4>& frame_records,
    const Intrinsics& camera, const PhotometricRule& rule);

}  // namespace headon::facetrack::reference
