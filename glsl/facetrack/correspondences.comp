#version 460
// Projective correspondences of the face tracker (paper §6.1.1's depth terms): each dense
// constraint's model vertex, posed by the candidate pose, is projected into the frame's depth level
// and matched to the frame point in the pixel it falls into — no search: the previous frame's pose
// is close, and a pixel lookup is what makes the dense term cheap enough per frame. The match is
// pruned when the vertex faces away from the camera (hidden by the head itself), the pixel has no
// surface record, the point lies farther than max_distance_m (occluders, hair, the background) or
// its normal turns away from the model's; kept ones are weighted down with their distance (Cauchy).
// The landmark constraints that follow copy their targets. Layout: the face fit's FitConstraint, so
// the face fit's Jacobian, normal-equation and solve passes take them unchanged.
// CPU reference: facetrack::reference::projective_correspondences.
#include "common/camera.glsl"
#include "common/facefit_interface.h"
#include "common/facetrack_interface.h"

layout(local_size_x = HEADON_FIT_WORKGROUP, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) readonly buffer State { FaceFitState state; };
layout(std430, binding = 1) readonly buffer Positions { vec4 positions[]; };          // model space
layout(std430, binding = 2) readonly buffer Normals { vec4 normals[]; };              // model space
layout(std430, binding = 3) readonly buffer ConstraintVertices { uint vertices[]; };  // render vertex per constraint
layout(std430, binding = 4) readonly buffer Surface { vec4 surface[]; };              // (depth, normal) per pixel
layout(std430, binding = 5) readonly buffer Landmarks { FitConstraint landmarks[]; };
layout(std430, binding = 6) writeonly buffer Constraints { FitConstraint constraints[]; };
layout(push_constant) uniform PushBlock { TrackCorrespondencePush pc; };

void main() {
    const uint id = gl_GlobalInvocationID.x;
    if (id >= pc.dense_count + pc.landmark_count) return;
    if (id >= pc.dense_count) {
        constraints[id] = landmarks[id - pc.dense_count];
        return;
    }
    const mat4 pose = state.candidate_pose;
    const uint v = vertices[id];
    const vec3 p = (pose * vec4(positions[v].xyz, 1.0)).xyz;
    const vec3 n = normalize(mat3(pose) * normals[v].xyz);

    FitConstraint c;
    c.target = vec4(p, 0.0);
    c.normal = vec4(n, 0.0);
    const vec2 pixel = p.xy / p.z * pc.intrinsics.xy + pc.intrinsics.zw;  // pixel centres at +0.5
    const ivec2 xy = ivec2(floor(pixel));
    const bool facing = p.z > 0.0 && -dot(n, normalize(p)) >= pc.min_facing_cos;
    if (facing && all(greaterThanEqual(xy, ivec2(0))) && all(lessThan(xy, ivec2(pc.width, pc.height)))) {
        const vec4 record = surface[uint(xy.y) * pc.width + uint(xy.x)];
        if (record.x > 0.0) {
            const vec3 q = back_project(vec2(xy), record.x, pc.intrinsics);
            const vec3 nq = record.yzw;
            const vec3 d = q - p;
            const float d2 = dot(d, d);
            if (d2 <= pc.max_distance_m * pc.max_distance_m && dot(nq, n) >= pc.min_normal_cos) {
                const float robust =
                    pc.robust_scale_m > 0.0 ? 1.0 / (1.0 + d2 / (pc.robust_scale_m * pc.robust_scale_m)) : 1.0;
                c.target = vec4(q, pc.point_weight * robust);
                c.normal = vec4(nq, pc.plane_weight * robust);
            }
        }
    }
    constraints[id] = c;
}
