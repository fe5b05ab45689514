#version 460
// The three weighted Jacobian rows of every point constraint (layout: glsl/common/facefit_interface.h).
// For the posed vertex p = R·m + t (m the model-space vertex at the candidate coefficients) and a
// constraint (q, n, w_point, w_plane), the residual is W·(p − q) with W = √w_point·I + (√(w_point +
// w_plane) − √w_point)·n nᵀ, so that |W(p − q)|² = w_point |p − q|² + w_plane (n·(p − q))².
// Derivatives of row k (w_k = row k of W): the pose increment rotates about the model's origin,
// p' = exp(ω)·(p − t) + t + τ, so ∂/∂ω = (R m) × w_k and ∂/∂τ = w_k; a morph target's column is
// w_k·(R Δ) = (Rᵀ w_k)·Δ, dotted in model space straight from the quantised deltas.
// CPU reference: facefit::reference::jacobian_rows.
//
// One constraint per invocation; the deltas are read as the blendshape kernel reads them (three
// uvec4 per group of 8 targets), the coefficients not at all.
#include "common/facefit_interface.h"

layout(local_size_x = HEADON_FIT_WORKGROUP, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) readonly buffer State { FaceFitState state; };
layout(std430, binding = 1) readonly buffer Positions { vec4 positions[]; };  // model space
layout(std430, binding = 2) readonly buffer ConstraintVertices { uint vertices[]; };
layout(std430, binding = 3) readonly buffer Constraints { FitConstraint constraints[]; };
layout(std430, binding = 4) readonly buffer Deltas { uvec4 deltas[]; };     // common/face_interface.h
layout(std430, binding = 5) readonly buffer Scales { vec4 scales[]; };      // metres per unit snorm
layout(std430, binding = 6) writeonly buffer Rows { vec4 rows[]; };
layout(push_constant) uniform PushBlock { JacobianPush pc; };

void main() {
    const uint id = gl_GlobalInvocationID.x;
    if (id >= pc.constraint_count) return;
    const mat4 pose = state.candidate_pose;
    const mat3 R = mat3(pose);
    const uint v = vertices[id];
    const vec3 m = positions[v].xyz;
    const vec3 rm = R * m;
    const vec3 p = rm + pose[3].xyz;
    const FitConstraint c = constraints[id];
    const float a = sqrt(c.target.w);
    const float b = sqrt(c.target.w + c.normal.w) - a;
    const vec3 n = c.normal.xyz;
    const vec3 e = p - c.target.xyz;
    const uint n_vertices = pc.vertex_count;
    for (uint k = 0u; k < HEADON_FIT_ROWS_PER_CONSTRAINT; ++k) {
        vec3 w = b * n[k] * n;
        w[k] += a;
        const vec3 u = transpose(R) * w;  // model-space direction of this row
        const uint base = (id * HEADON_FIT_ROWS_PER_CONSTRAINT + k) * HEADON_FIT_ROW_VEC4S;
        const vec3 rotation = cross(rm, w);
        rows[base] = vec4(rotation, w.x);
        rows[base + 1u] = vec4(w.yz, dot(w, e), 0.0);
        for (uint g = 0u; g < HEADON_FACE_GROUPS; ++g) {
            const uvec4 qx = deltas[(3u * g) * n_vertices + v];
            const uvec4 qy = deltas[(3u * g + 1u) * n_vertices + v];
            const uvec4 qz = deltas[(3u * g + 2u) * n_vertices + v];
            vec4 lo, hi;
            lo.xy = u.x * unpackSnorm2x16(qx.x) + u.y * unpackSnorm2x16(qy.x) + u.z * unpackSnorm2x16(qz.x);
            lo.zw = u.x * unpackSnorm2x16(qx.y) + u.y * unpackSnorm2x16(qy.y) + u.z * unpackSnorm2x16(qz.y);
            hi.xy = u.x * unpackSnorm2x16(qx.z) + u.y * unpackSnorm2x16(qy.z) + u.z * unpackSnorm2x16(qz.z);
            hi.zw = u.x * unpackSnorm2x16(qx.w) + u.y * unpackSnorm2x16(qy.w) + u.z * unpackSnorm2x16(qz.w);
            rows[base + 2u + 2u * g] = lo * scales[2u * g];
            rows[base + 3u + 2u * g] = hi * scales[2u * g + 1u];
        }
    }
}
