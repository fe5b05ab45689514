#version 460
// The morph targets' displacement of every proxy vertex they move: Σ_t c_t Δ_t, with
// c_t = w_t − rest_t (io::MorphTargets; compute/body/deform_passes.h packs c on the CPU). Invocation
// sparse_count writes the zero displacement that every unmoved vertex points to, so the skin kernel
// reads one displacement per vertex without a branch.
// CPU reference: body::reference::deform (compute/body/deform_reference.h).
//
// Fast on lavapipe: one sparse vertex per invocation, a 16-byte load per target, the coefficients
// read four at a time at the same address in every lane.
#include "common/body_interface.h"

layout(local_size_x = HEADON_BODY_WORKGROUP, local_size_y = 1, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Deltas { vec4 deltas[]; };              // [t · sparse_count + k]
layout(std430, binding = 1) readonly buffer Coefficients { vec4 coefficients[]; };  // target_count, zero-padded to 4
layout(std430, binding = 2) writeonly buffer Offsets { vec4 offsets[]; };           // sparse_count + 1
layout(push_constant) uniform PushBlock { BodyMorphPush pc; };

void main() {
    const uint k = gl_GlobalInvocationID.x;
    if (k > pc.sparse_count) return;
    const uint kk = min(k, max(pc.sparse_count, 1u) - 1u);
    const uint n = pc.sparse_count;
    vec3 sum = vec3(0.0);
    // Four targets per step: one coefficient load (the same address in every lane) per four deltas.
    // Deltas past target_count exist (zero-padded to a multiple of 4), so the step has no branch.
    for (uint g = 0u; 4u * g < pc.target_count; ++g) {
        const vec4 c = coefficients[g];
        const uint base = 4u * g * n + kk;
        sum += c.x * deltas[base].xyz + c.y * deltas[base + n].xyz + c.z * deltas[base + 2u * n].xyz +
               c.w * deltas[base + 3u * n].xyz;
    }
    offsets[k] = vec4(k < pc.sparse_count ? sum : vec3(0.0), 0.0);
}
