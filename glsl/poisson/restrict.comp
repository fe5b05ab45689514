#version 460
// Restriction of a level to the next coarser one (the multigrid's coarse problem for the
// correction). Coarse cell (X, Y) is unknown when every child (2X + i, 2Y + j) inside the level is;
// then it gets the sum of its children's residuals r = b − (d·u − Σ_q c_q·u_q) as right-hand side,
// and the operator ½·Pᵀ A P with P piecewise constant over the cell: diagonal = ½ (Σ children's
// diagonals − the couplings between them), coupling to a neighbour cell = ½ Σ the couplings of the
// pairs across that side whose outer pixel is unknown. In the interior this is the same 5-point
// operator (4, 1, 1, 1, 1), which summed residuals match in scale (spacing 2h: 4× the operator, four
// children); at the region's edge it keeps where the boundary lies. Cells with a fixed child are
// fixed (a zero correction): including them lets the coarse region outgrow the fine one, which
// over-corrects and diverges (measured, docs/performance.md). The coarse iterate starts at 0.
// Specification: compute/poisson/poisson_passes.h; CPU reference: poisson::reference::restrict_residual.
#include "common/poisson_interface.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Iterate { vec4 u[]; };
layout(std430, binding = 1) readonly buffer System { vec4 system_in[]; };
layout(std430, binding = 2) readonly buffer Couplings { vec4 couplings[]; };
layout(std430, binding = 3) writeonly buffer CoarseSystem { vec4 coarse_system[]; };
layout(std430, binding = 4) writeonly buffer CoarseCouplings { vec4 coarse_couplings[]; };
layout(std430, binding = 5) writeonly buffer CoarseIterate { vec4 coarse_u[]; };
layout(push_constant) uniform PushBlock { PoissonLevelPush pc; };

uint at(uint x, uint y) { return y * pc.width + x; }

// Whether fine pixel (x, y) is unknown; coordinates outside the level (as uints: wrapped) are not.
float unknown(uint x, uint y) {
    return (x < pc.width && y < pc.height) ? float(system_in[at(min(x, pc.width - 1u), min(y, pc.height - 1u))].w > 0.0) : 0.0;
}

vec3 residual(uint x, uint y, vec4 s, vec4 k) {
    const uint i = at(x, y);
    const uint left = x > 0u ? i - 1u : i, right = x + 1u < pc.width ? i + 1u : i;
    const uint up = y > 0u ? i - pc.width : i, down = y + 1u < pc.height ? i + pc.width : i;
    const vec3 neighbours = ((k.x * u[left].xyz + k.y * u[right].xyz) + k.z * u[up].xyz) + k.w * u[down].xyz;
    return s.xyz - (s.w * u[i].xyz - neighbours);
}

void main() {
    const uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= pc.coarse_width || id.y >= pc.coarse_height) return;
    // Children beyond an odd right or bottom border are read clamped and count as absent.
    const uint x0 = 2u * id.x, y0 = 2u * id.y;
    const uint x1 = min(x0 + 1u, pc.width - 1u), y1 = min(y0 + 1u, pc.height - 1u);
    const bool in_x = x0 + 1u < pc.width, in_y = y0 + 1u < pc.height;
    const vec4 s00 = system_in[at(x0, y0)], s10 = system_in[at(x1, y0)];
    const vec4 s01 = system_in[at(x0, y1)], s11 = system_in[at(x1, y1)];
    const bool all_unknown = s00.w > 0.0 && (!in_x || s10.w > 0.0) && (!in_y || s01.w > 0.0) &&
                             (!(in_x && in_y) || s11.w > 0.0);
    const uint ci = id.y * pc.coarse_width + id.x;
    coarse_u[ci] = vec4(0.0);
    if (!all_unknown) {
        coarse_system[ci] = vec4(0.0);
        coarse_couplings[ci] = vec4(0.0);
        return;
    }
    const float px = float(in_x), py = float(in_y), pxy = px * py;
    const vec4 k00 = couplings[at(x0, y0)], k10 = couplings[at(x1, y0)];
    const vec4 k01 = couplings[at(x0, y1)], k11 = couplings[at(x1, y1)];
    const vec3 r = ((residual(x0, y0, s00, k00) + px * residual(x1, y0, s10, k10)) + py * residual(x0, y1, s01, k01)) +
                   pxy * residual(x1, y1, s11, k11);
    // Pairs inside the cell (present children are all unknown).
    const float inner = px * (k00.y + k10.x) + pxy * (k01.y + k11.x) + py * (k00.w + k01.z) + pxy * (k10.w + k11.z);
    const float diagonal = ((s00.w + px * s10.w) + py * s01.w) + pxy * s11.w - inner;
    // Pairs across each side whose outer pixel is unknown (x0 − 1 wraps to a huge uint at 0: not unknown).
    const float left = k00.x * unknown(x0 - 1u, y0) + py * k01.x * unknown(x0 - 1u, y1);
    const float right = px * (k10.y * unknown(x1 + 1u, y0) + py * k11.y * unknown(x1 + 1u, y1));
    const float top = k00.z * unknown(x0, y0 - 1u) + px * k10.z * unknown(x1, y0 - 1u);
    const float bottom = py * (k01.w * unknown(x0, y1 + 1u) + px * k11.w * unknown(x1, y1 + 1u));
    coarse_system[ci] = vec4(r, 0.5 * diagonal);
    coarse_couplings[ci] = 0.5 * vec4(left, right, top, bottom);
}
