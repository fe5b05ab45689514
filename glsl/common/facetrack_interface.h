// Records shared by compute/facetrack and glsl/facetrack: the per-frame face tracker's projective
// correspondences. The tracker's unknowns and rows are the face fit's (common/facefit_interface.h),
// with the identity frozen (FitSolvePush::frozen_targets).
#ifndef HEADON_FACETRACK_INTERFACE_H
#define HEADON_FACETRACK_INTERFACE_H
#include "common/shared_types.h"

HEADON_SHADER_NAMESPACE_BEGIN

struct TrackCorrespondencePush {
    vec4 intrinsics;       // fx, fy, cx, cy of the depth level searched
    uint width, height;    // of that level
    uint dense_count;      // constraints 0 … dense_count − 1 look up the depth frame
    uint landmark_count;   // the next landmark_count copy their fixed targets
    float max_distance_m;  // a frame point farther from the posed vertex is no match
    float min_normal_cos;  // nor one whose normal turns further away from the model's
    float point_weight;    // weights of a kept dense constraint
    float plane_weight;
    float robust_scale_m;  // Cauchy weight 1 / (1 + (d / scale)²) of a match at distance d; 0: off
    float min_facing_cos;  // the model normal must face the camera: −n·p̂ ≥ this
    uint pad0, pad1;
};
HEADON_CHECK_SIZE(TrackCorrespondencePush, 64);

// RGB-only mode: one of the 68 detected landmarks (facetrack/landmarks_2d.comp). A point landmark
// pulls its model vertex onto the camera ray through `pixel`; a contour landmark (the jaw, which
// follows the visible silhouette, not a fixed vertex) only across the contour: onto the plane
// through the camera centre that holds the ray and the contour's image tangent.
struct TrackLandmark2d {
    vec2 pixel;       // detected position (pixel centres at +0.5)
    float weight;     // per px² of reprojection error; 0: unused
    float contour;    // 1: a contour landmark (tangent below), 0: a point
    vec2 tangent;     // the contour's image direction at the landmark (unit), contour landmarks only
    float pad0, pad1;
};
HEADON_CHECK_SIZE(TrackLandmark2d, 32);

struct TrackLandmark2dPush {
    vec4 intrinsics;        // fx, fy, cx, cy of the colour camera
    uint landmark_count;
    uint first_vertex;      // the landmarks' vertices start here in the constraint-vertex list
    float robust_scale_px;  // Cauchy weight 1 / (1 + (e / scale)²) of a reprojection error e; 0: off
    float min_depth_m;      // a vertex nearer (or behind the camera) gets no constraint
};
HEADON_CHECK_SIZE(TrackLandmark2dPush, 32);

// RGB-only mode's dense photometric term (facetrack/photometric.comp): per photometric vertex its
// model colour (albedo × SH shading, fixed over the frame's iterations) and a visibility weight; the
// frame as three vec4 per pixel: colour (RGB in [0, 1]), ∂/∂x and ∂/∂y of it (per pixel).
struct TrackPhotometricPush {
    vec4 intrinsics;         // fx, fy, cx, cy of the colour camera
    uint width, height;      // of the colour frame
    uint vertex_count;       // photometric vertices (3 constraints each: R, G, B)
    uint first_vertex;       // their vertices start here in the constraint-vertex list
    uint first_constraint;   // their constraints start here in the constraint buffer
    float weight;            // per constraint, per unit² of intensity residual
    float robust_scale;      // Cauchy scale of the intensity residual; 0: off
    float min_gradient;      // |∂r/∂p| below this (intensity per metre): no constraint (flat image)
};
HEADON_CHECK_SIZE(TrackPhotometricPush, 48);

HEADON_SHADER_NAMESPACE_END

#endif
