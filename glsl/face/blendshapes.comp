#version 460
// v = neutral + Σ_t coefficient_t · scale_t · snorm16_t for every render vertex.
// CPU reference: face::reference::evaluate (compute/face/blendshape_reference.h).
//
// Fast on lavapipe (docs/performance.md): one vertex per invocation, each group of 8 targets read as three
// uvec4 (one per axis) — 60 per-lane loads per vertex for 160 targets — and the coefficients and
// scales read at addresses that are the same for every lane in straight-line code (no loop, no
// early return), so that they stay scalar loads. Layout: glsl/common/face_interface.h.
#include "common/face_interface.h"

layout(local_size_x = HEADON_FACE_WORKGROUP, local_size_y = 1, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Neutral { vec4 neutral[]; };            // xyz metres, w = 1
layout(std430, binding = 1) readonly buffer Deltas { uvec4 deltas[]; };             // see the header
layout(std430, binding = 2) readonly buffer Coefficients { vec4 coefficients[]; };  // HEADON_FACE_MAX_TARGETS
layout(std430, binding = 3) readonly buffer Scales { vec4 scales[]; };              // metres per unit snorm
layout(std430, binding = 4) writeonly buffer Positions { vec4 positions[]; };
layout(push_constant) uniform PushBlock { BlendshapePush pc; };

// One axis of one group: 8 snorm16 deltas dotted with their 8 weights.
float plane(uvec4 q, vec4 wa, vec4 wb) {
    return dot(unpackSnorm2x16(q.x), wa.xy) + dot(unpackSnorm2x16(q.y), wa.zw) +
           dot(unpackSnorm2x16(q.z), wb.xy) + dot(unpackSnorm2x16(q.w), wb.zw);
}

#define GROUP(g)                                                                   \
    {                                                                              \
        const vec4 wa = coefficients[2 * g] * scales[2 * g];                       \
        const vec4 wb = coefficients[2 * g + 1] * scales[2 * g + 1];               \
        sum.x += plane(deltas[(3 * g) * n + v], wa, wb);                           \
        sum.y += plane(deltas[(3 * g + 1) * n + v], wa, wb);                       \
        sum.z += plane(deltas[(3 * g + 2) * n + v], wa, wb);                       \
    }

void main() {
    const uint n = pc.vertex_count;
    const uint id = gl_GlobalInvocationID.x;
    const uint v = min(id, n - 1u);  // the tail's extra lanes redo the last vertex and do not store
    vec3 sum = vec3(0.0);
    GROUP(0) GROUP(1) GROUP(2) GROUP(3) GROUP(4) GROUP(5) GROUP(6) GROUP(7) GROUP(8) GROUP(9)
    GROUP(10) GROUP(11) GROUP(12) GROUP(13) GROUP(14) GROUP(15) GROUP(16) GROUP(17) GROUP(18) GROUP(19)
    if (id < n) positions[id] = vec4(neutral[v].xyz + sum, 1.0);
}
