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

HEADON_SHADER_NAMESPACE_END

#endif
