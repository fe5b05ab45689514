#version 460
// The expression displacements at each proxy vertex's correspondence: Δ_t(p) = R · Σ_i b_i Δ_t(v_i)
// over the corners v_i of its triangle, for the proxy vertices whose correspondence is kept inside
// the transfer region (zero elsewhere); R is the fit's model → proxy rotation. One invocation per
// proxy vertex (x) and group of 8 targets (y): the group's three delta planes are read as uvec4 per
// corner, as face/blendshapes reads them (layout: glsl/common/face_interface.h).
// CPU reference: transfer::reference::deltas (compute/transfer/transfer_reference.h).
#include "common/face_interface.h"
#include "common/transfer_interface.h"

layout(local_size_x = HEADON_TRANSFER_WORKGROUP, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) readonly buffer Correspondences { TransferCorrespondence correspondences[]; };
layout(std430, binding = 1) readonly buffer Triangles { uvec4 triangles[]; };  // a, b, c, flags
layout(std430, binding = 2) readonly buffer Deltas { uvec4 deltas[]; };        // the face model's
layout(std430, binding = 3) readonly buffer Scales { float scales[]; };        // metres per unit snorm
layout(std430, binding = 4) writeonly buffer Out { vec4 out_deltas[]; };       // [target · proxy_count + vertex]
layout(push_constant) uniform PushBlock { TransferDeltaPush pc; };

void main() {
    const uint id = gl_GlobalInvocationID.x;
    if (id >= pc.proxy_count) return;
    const uint group = pc.first_target / HEADON_FACE_TARGETS_PER_GROUP + gl_GlobalInvocationID.y;
    const TransferCorrespondence c = correspondences[id];
    const bool carried = (c.status & HEADON_TRANSFER_REGION) != 0u;
    const uvec4 tri = carried ? triangles[c.triangle] : uvec4(0u);
    const vec3 w = carried ? c.barycentric.xyz : vec3(0.0);
    const uint n = pc.vertex_count;

    // Per axis, the 8 targets' snorm values summed over the corners with their weights.
    vec4 lo[3], hi[3];
    for (uint axis = 0u; axis < 3u; ++axis) {
        lo[axis] = vec4(0.0);
        hi[axis] = vec4(0.0);
        for (uint k = 0u; k < 3u; ++k) {
            const uvec4 q = deltas[(group * 3u + axis) * n + tri[k]];
            lo[axis] += w[k] * vec4(unpackSnorm2x16(q.x), unpackSnorm2x16(q.y));
            hi[axis] += w[k] * vec4(unpackSnorm2x16(q.z), unpackSnorm2x16(q.w));
        }
    }
    const mat3 r = mat3(pc.rotation);
    for (uint j = 0u; j < HEADON_FACE_TARGETS_PER_GROUP; ++j) {
        const uint target = group * HEADON_FACE_TARGETS_PER_GROUP + j;
        if (target < pc.first_target || target >= pc.first_target + pc.target_count) continue;
        const vec3 model_delta = j < 4u ? vec3(lo[0][j], lo[1][j], lo[2][j]) : vec3(hi[0][j - 4u], hi[1][j - 4u], hi[2][j - 4u]);
        out_deltas[(target - pc.first_target) * pc.proxy_count + id] = vec4(r * (scales[target] * model_delta), 0.0);
    }
}
