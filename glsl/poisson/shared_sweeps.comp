#version 460
// Several sweeps of a small level in one pass: one workgroup holds the whole level (at most
// HEADON_POISSON_SHARED_PIXELS pixels) in shared memory and runs `sweeps` damped Jacobi sweeps, the
// same arithmetic as sweep.comp. On lavapipe a pass costs ~30–50 µs whatever its size (measured:
// docs/performance.md, "Poisson blend"), so a small level's pre-, post- or coarsest sweeps as one
// pass each cost less than as one pass per sweep. CPU reference: poisson::reference::jacobi_sweep,
// `sweeps` times.
#include "common/poisson_interface.h"

layout(local_size_x = HEADON_POISSON_SHARED_PIXELS, local_size_y = 1, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Iterate { vec4 u[]; };
layout(std430, binding = 1) readonly buffer System { vec4 system_in[]; };
layout(std430, binding = 2) readonly buffer Couplings { vec4 couplings[]; };
layout(std430, binding = 3) writeonly buffer Next { vec4 next[]; };
layout(push_constant) uniform PushBlock { PoissonLevelPush pc; };

shared vec4 level_u[HEADON_POISSON_SHARED_PIXELS];

void main() {
    const uint i = gl_LocalInvocationID.x;
    const uint pixels = pc.width * pc.height;
    const bool inside = i < pixels;
    const uint x = inside ? i % pc.width : 0u, y = inside ? i / pc.width : 0u;
    const uint j = inside ? i : 0u;
    const uint left = x > 0u ? j - 1u : j, right = x + 1u < pc.width ? j + 1u : j;
    const uint up = y > 0u ? j - pc.width : j, down = y + 1u < pc.height ? j + pc.width : j;
    const vec4 s = system_in[j], k = couplings[j];
    vec4 c = u[j];
    if (inside) level_u[i] = c;
    barrier();
    for (uint sweep = 0u; sweep < pc.sweeps; ++sweep) {
        const vec3 neighbours = ((k.x * level_u[left].xyz + k.y * level_u[right].xyz) + k.z * level_u[up].xyz) +
                                k.w * level_u[down].xyz;
        const vec3 jacobi = (neighbours + s.xyz) / max(s.w, 1e-30);
        c = s.w > 0.0 ? vec4(mix(c.xyz, jacobi, pc.omega), 0.0) : c;
        barrier();
        if (inside) level_u[i] = c;
        barrier();
    }
    if (inside) next[i] = c;
}
