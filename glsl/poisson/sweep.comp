#version 460
// One damped Jacobi sweep of a level: u' = (1 − ω)·u + ω·(Σ_q c_q·u_q + b) / d at unknown pixels
// (d the diagonal, c_q the couplings), fixed pixels (d = 0) copied. Specification:
// compute/poisson/poisson_passes.h; CPU reference: poisson::reference::jacobi_sweep.
// Neighbours are read clamped to the window; a missing one has coupling 0, so no branch.
#include "common/poisson_interface.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Iterate { vec4 u[]; };
layout(std430, binding = 1) readonly buffer System { vec4 system_in[]; };
layout(std430, binding = 2) readonly buffer Couplings { vec4 couplings[]; };
layout(std430, binding = 3) writeonly buffer Next { vec4 next[]; };
layout(push_constant) uniform PushBlock { PoissonLevelPush pc; };

void main() {
    const uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= pc.width || id.y >= pc.height) return;
    const uint i = id.y * pc.width + id.x;
    const uint left = id.x > 0u ? i - 1u : i, right = id.x + 1u < pc.width ? i + 1u : i;
    const uint up = id.y > 0u ? i - pc.width : i, down = id.y + 1u < pc.height ? i + pc.width : i;
    const vec4 c = u[i], s = system_in[i], k = couplings[i];
    const vec3 neighbours = ((k.x * u[left].xyz + k.y * u[right].xyz) + k.z * u[up].xyz) + k.w * u[down].xyz;
    const vec3 jacobi = (neighbours + s.xyz) / max(s.w, 1e-30);
    next[i] = s.w > 0.0 ? vec4(mix(c.xyz, jacobi, pc.omega), 0.0) : c;
}
