// The body of facefit/jacobian.comp and facetrack/jacobian.comp: rows of ROW_VEC4S vec4s holding
// GROUPS target groups from pc.first_group on (the includer defines both; see that file's header).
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
        const uint base = (id * HEADON_FIT_ROWS_PER_CONSTRAINT + k) * ROW_VEC4S;
        const vec3 rotation = cross(rm, w);
        rows[base] = vec4(rotation, w.x);
        rows[base + 1u] = vec4(w.yz, dot(w, e), 0.0);
        for (uint g = 0u; g < GROUPS; ++g) {
            const uint source = min(pc.first_group + g, HEADON_FACE_GROUPS - 1u);
            const float inside = pc.first_group + g < HEADON_FACE_GROUPS ? 1.0 : 0.0;  // past the model: zero columns
            const uvec4 qx = deltas[(3u * source) * n_vertices + v];
            const uvec4 qy = deltas[(3u * source + 1u) * n_vertices + v];
            const uvec4 qz = deltas[(3u * source + 2u) * n_vertices + v];
            vec4 lo, hi;
            lo.xy = u.x * unpackSnorm2x16(qx.x) + u.y * unpackSnorm2x16(qy.x) + u.z * unpackSnorm2x16(qz.x);
            lo.zw = u.x * unpackSnorm2x16(qx.y) + u.y * unpackSnorm2x16(qy.y) + u.z * unpackSnorm2x16(qz.y);
            hi.xy = u.x * unpackSnorm2x16(qx.z) + u.y * unpackSnorm2x16(qy.z) + u.z * unpackSnorm2x16(qz.z);
            hi.zw = u.x * unpackSnorm2x16(qx.w) + u.y * unpackSnorm2x16(qy.w) + u.z * unpackSnorm2x16(qz.w);
            rows[base + 2u + 2u * g] = inside * lo * scales[2u * source];
            rows[base + 3u + 2u * g] = inside * hi * scales[2u * source + 1u];
        }
    }
}
