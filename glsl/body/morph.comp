#version 460
// The morph targets' displacement of every proxy vertex they move: Σ_t c_t Δ_t, with
// c_t = w_t − rest_t (io::MorphTargets; compute/body/deform_passes.h packs c on the CPU). Invocation
// sparse_count writes the zero displacement that every unmoved vertex points to, so the skin kernel
// reads one displacement per vertex without a branch.
// CPU reference: body::reference::deform (compute/body/deform_reference.h).
//
// Fast on lavapipe: one sparse vertex per invocation, a 16-byte load per target, the coefficient
// read at the same address in every lane (a scalar load).
#include "common/body_interface.h"

layout(local_size_x = HEADON_BODY_WORKGROUP, local_size_y = 1, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Deltas { vec4 deltas[]; };              // [t · sparse_count + k]
layout(std430, binding = 1) readonly buffer Coefficients { float coefficients[]; };  // target_count
layout(std430, binding = 2) writeonly buffer Offsets { vec4 offsets[]; };           // sparse_count + 1
layout(push_constant) uniform PushBlock { BodyMorphPush pc; };

void main() {
    const uint k = gl_GlobalInvocationID.x;
    if (k > pc.sparse_count) return;
    const uint kk = min(k, max(pc.sparse_count, 1u) - 1u);
    vec3 sum = vec3(0.0);
    if (pc.sparse_count > 0u)
        for (uint t = 0u; t < pc.target_count; ++t) sum += coefficients[t] * deltas[t * pc.sparse_count + kk].xyz;
    offsets[k] = vec4(k < pc.sparse_count ? sum : vec3(0.0), 0.0);
}
