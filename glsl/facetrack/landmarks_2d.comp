#version 460
// The RGB-only mode's sparse term (issue 11, paper §6.1.1's landmark term without depth): each of
// the 68 detected landmarks against its model vertex, posed by the candidate pose, written as a
// face fit constraint (FitConstraint) so that the face fit's Jacobian, normal-equation and solve
// passes take it unchanged.
//
// A point landmark becomes a point-to-ray constraint: the ray through the landmark's pixel passes
// through the camera centre, so with target 0 and the weights (W, −W) along the ray's direction d
// the Jacobian body's rows are √W (I − d dᵀ) p — the vertex's distance to the ray, exactly linear in
// p. A contour landmark (the jaw) is a point-to-plane constraint on the plane through the camera
// centre holding the ray and the contour's image tangent: the vertex may slide along the contour.
// W = weight · fx·fy / z² turns metres at the vertex's depth z into pixels, so the energy is the
// reprojection error in px² to first order (the distance to the ray is z·tan of the angle, the
// pixel error f·tan). Robust: Cauchy on the pixel error at the candidate pose, re-weighted every
// iteration. CPU reference: facetrack::reference::landmark_2d_constraints.
#include "common/facefit_interface.h"
#include "common/facetrack_interface.h"

layout(local_size_x = HEADON_FIT_WORKGROUP, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) readonly buffer State { FaceFitState state; };
layout(std430, binding = 1) readonly buffer Positions { vec4 positions[]; };          // model space
layout(std430, binding = 2) readonly buffer ConstraintVertices { uint vertices[]; };  // render vertex per constraint
layout(std430, binding = 3) readonly buffer Landmarks { TrackLandmark2d landmarks[]; };
layout(std430, binding = 4) writeonly buffer Constraints { FitConstraint constraints[]; };
layout(push_constant) uniform PushBlock { TrackLandmark2dPush pc; };

void main() {
    const uint id = gl_GlobalInvocationID.x;
    if (id >= pc.landmark_count) return;
    const TrackLandmark2d l = landmarks[id];
    const mat4 pose = state.candidate_pose;
    const vec3 p = (pose * vec4(positions[vertices[pc.first_vertex + id]].xyz, 1.0)).xyz;
    FitConstraint c;
    c.target = vec4(0.0);
    c.normal = vec4(0.0);
    if (l.weight > 0.0 && p.z >= pc.min_depth_m) {
        const vec2 f = pc.intrinsics.xy;
        const vec3 d = normalize(vec3((l.pixel - pc.intrinsics.zw) / f, 1.0));
        const vec2 error = p.xy / p.z * f + pc.intrinsics.zw - l.pixel;
        float e2;
        vec3 n;
        if (l.contour > 0.0) {
            const vec2 across = vec2(-l.tangent.y, l.tangent.x);
            const float e = dot(error, across);
            e2 = e * e;
            n = normalize(cross(d, vec3(l.tangent / f, 0.0)));
        } else {
            e2 = dot(error, error);
            n = d;
        }
        const float robust = pc.robust_scale_px > 0.0 ? 1.0 / (1.0 + e2 / (pc.robust_scale_px * pc.robust_scale_px)) : 1.0;
        const float w = l.weight * robust * (f.x * f.y) / (p.z * p.z);
        if (l.contour > 0.0) {
            c.normal = vec4(n, w);
        } else {
            c.target.w = w;
            c.normal = vec4(n, -w);
        }
    }
    constraints[id] = c;
}
