#version 460
// Prolongation of a coarse correction onto the finer level: u' = u + up(e) at unknown pixels, with
// up() bilinear at the fine pixel's centre (coarse index position x/2 − ¼; beyond the coarse window
// the correction is 0), fixed pixels copied. Specification: compute/poisson/poisson_passes.h; CPU reference:
// poisson::reference::prolong_correction.
#include "common/poisson_interface.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Correction { vec4 e[]; };
layout(std430, binding = 1) readonly buffer Iterate { vec4 u[]; };
layout(std430, binding = 2) readonly buffer System { vec4 system_in[]; };
layout(std430, binding = 3) writeonly buffer Next { vec4 next[]; };
layout(push_constant) uniform PushBlock { PoissonLevelPush pc; };

void main() {
    const uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= pc.width || id.y >= pc.height) return;
    // Fine x lies at coarse index position x/2 − ¼: first index x0 = floor(x/2 − ¼) = (x − 1) >> 1
    // (arithmetic, −1 at x = 0) with weight ¼ for even x and ¾ for odd x, the second x0 + 1. An index
    // outside the coarse window reads as a zero correction (read clamped, weighted 0).
    const int cw = int(pc.coarse_width), ch = int(pc.coarse_height);
    const int sx = (int(id.x) - 1) >> 1, sy = (int(id.y) - 1) >> 1;
    const uint x0 = uint(clamp(sx, 0, cw - 1)), x1 = uint(clamp(sx + 1, 0, cw - 1));
    const uint y0 = uint(clamp(sy, 0, ch - 1)), y1 = uint(clamp(sy + 1, 0, ch - 1));
    const float fx = (id.x & 1u) != 0u ? 0.75 : 0.25, fy = (id.y & 1u) != 0u ? 0.75 : 0.25;
    const float wx0 = sx >= 0 ? fx : 0.0, wx1 = sx + 1 < cw ? 1.0 - fx : 0.0;
    const float wy0 = sy >= 0 ? fy : 0.0, wy1 = sy + 1 < ch ? 1.0 - fy : 0.0;
    const vec3 top = wx0 * e[y0 * pc.coarse_width + x0].xyz + wx1 * e[y0 * pc.coarse_width + x1].xyz;
    const vec3 bottom = wx0 * e[y1 * pc.coarse_width + x0].xyz + wx1 * e[y1 * pc.coarse_width + x1].xyz;
    const vec3 up = wy0 * top + wy1 * bottom;
    const uint i = id.y * pc.width + id.x;
    const vec4 c = u[i];
    next[i] = system_in[i].w > 0.0 ? vec4(c.xyz + up, 0.0) : c;
}
