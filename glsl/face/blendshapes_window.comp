#version 460
// v = base + Σ_t coefficient_t · scale_t · snorm16_t over the HEADON_FACE_WINDOW_GROUPS target groups
// from pc.first_group on, for every render vertex: the face tracker's mesh, whose base (the fixed
// identity's targets before the window, evaluated once a frame by face/blendshapes) leaves only the
// expressions' groups to sum per iteration — 24 instead of 60 per-lane delta loads per vertex.
// Same shape as face/blendshapes (straight-line code, uniform coefficient loads).
// CPU reference: face::reference::evaluate of all the coefficients (base's and window's together).
#include "common/face_interface.h"

layout(local_size_x = HEADON_FACE_WORKGROUP, local_size_y = 1, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Base { vec4 base[]; };                  // xyz metres, w = 1
layout(std430, binding = 1) readonly buffer Deltas { uvec4 deltas[]; };             // common/face_interface.h
layout(std430, binding = 2) readonly buffer Coefficients { vec4 coefficients[]; };  // HEADON_FACE_MAX_TARGETS
layout(std430, binding = 3) readonly buffer Scales { vec4 scales[]; };              // metres per unit snorm
layout(std430, binding = 4) writeonly buffer Positions { vec4 positions[]; };
layout(push_constant) uniform PushBlock { BlendshapePush pc; };

float plane(uvec4 q, vec4 wa, vec4 wb) {
    return dot(unpackSnorm2x16(q.x), wa.xy) + dot(unpackSnorm2x16(q.y), wa.zw) +
           dot(unpackSnorm2x16(q.z), wb.xy) + dot(unpackSnorm2x16(q.w), wb.zw);
}

// Window group k; groups past the model's last read the last one with zero weight.
#define GROUP(k)                                                                        \
    {                                                                                   \
        const uint g = min(pc.first_group + k, HEADON_FACE_GROUPS - 1u);                \
        const float inside = pc.first_group + k < HEADON_FACE_GROUPS ? 1.0 : 0.0;       \
        const vec4 wa = inside * coefficients[2u * g] * scales[2u * g];                 \
        const vec4 wb = inside * coefficients[2u * g + 1u] * scales[2u * g + 1u];       \
        sum.x += plane(deltas[(3u * g) * n + v], wa, wb);                               \
        sum.y += plane(deltas[(3u * g + 1u) * n + v], wa, wb);                          \
        sum.z += plane(deltas[(3u * g + 2u) * n + v], wa, wb);                          \
    }

void main() {
    const uint n = pc.vertex_count;
    const uint id = gl_GlobalInvocationID.x;
    const uint v = min(id, n - 1u);
    vec3 sum = vec3(0.0);
    GROUP(0u) GROUP(1u) GROUP(2u) GROUP(3u) GROUP(4u) GROUP(5u) GROUP(6u) GROUP(7u)
    if (id < n) positions[id] = vec4(base[v].xyz + sum, 1.0);
}
