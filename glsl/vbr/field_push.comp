#version 460
// Push of the push–pull field extension: F = w·v + (1 − w)·up(F_coarser), F.w = up(F_coarser).w, with
// up() bilinear at the fine pixel's centre, coarse indices clamped to the edge. Specification:
// compute/vbr/field_extension.h; CPU reference: vbr::reference::extend_field.
//
// Fast on lavapipe (measured on the AMD EPYC host, 640×480×3, same run): every storage-buffer
// access is a loop over the SIMD lanes, so the cost follows the accesses. One invocation makes the
// 4×4 fine pixels under a 2×2 block of coarse pixels, which all interpolate within the coarse 4×4
// around it: 16 + 16 reads and 16 writes for 16 pixels (one pixel per invocation: 4 + 1 reads and
// 1 write each). 217 ms → 123 ms (2×2 fine pixels) → 71 ms (4×4); a plain vec4 copy of the same
// field takes ~50 ms. Layer in z.
#include "common/vbr_field_interface.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Pulled { vec4 pulled[]; };   // P_l
layout(std430, binding = 1) readonly buffer Coarser { vec4 coarser[]; }; // F_{l+1} (or P_L)
layout(std430, binding = 2) writeonly buffer Filled { vec4 filled[]; };  // F_l
layout(push_constant) uniform PushBlock { FieldLevelPush pc; };

// The coarser level as F: the last pulled level counts as fully known wherever anything was.
vec4 coarse_at(uint row, uint x) {
    const vec4 c = coarser[row + x];
    return pc.coarse_is_top != 0u ? vec4(c.xyz, float(c.w > 0.0)) : c;
}

// F at fine pixel (x, y) from its own pulled value and the bilinear sample `up`; nothing beyond an
// odd right or bottom border.
void fill(uint x, uint y, uint layer_base, vec4 up) {
    if (x >= pc.fine_width || y >= pc.fine_height) return;
    const uint i = layer_base + y * pc.fine_width + x;
    const vec4 own = pulled[i];
    const float w = clamp(own.w, 0.0, 1.0);
    // A known pixel (w = 1) keeps its value exactly: 1·v + 0·up (and w·v is 0, not 0·NaN, where w = 0).
    filled[i] = vec4(mix(vec3(0.0), w * own.xyz, bvec3(w > 0.0)) + (1.0 - w) * up.xyz, up.w);
}

// One coarse row (indices x0 … x3 = X−1 … X+2, edge-clamped) interpolated at the fine columns
// 2X … 2X+3, which lie at coarse X − ¼, X + ¼, X + ¾, X + 1¼; in the reference's order (rows first).
void across(uint row, uint x0, uint x1, uint x2, uint x3, out vec4 h0, out vec4 h1, out vec4 h2, out vec4 h3) {
    const vec4 c0 = coarse_at(row, x0), c1 = coarse_at(row, x1), c2 = coarse_at(row, x2), c3 = coarse_at(row, x3);
    h0 = 0.25 * c0 + 0.75 * c1;
    h1 = 0.75 * c1 + 0.25 * c2;
    h2 = 0.25 * c1 + 0.75 * c2;
    h3 = 0.75 * c2 + 0.25 * c3;
}

void main() {
    const uvec3 id = gl_GlobalInvocationID;  // coarse block (2X, 2Y) … (2X+1, 2Y+1), layer
    const uvec2 c = 2u * id.xy;
    if (c.x >= pc.coarse_width || c.y >= pc.coarse_height) return;
    const uvec2 last = uvec2(pc.coarse_width, pc.coarse_height) - 1u;
    const uint x0 = max(c.x, 1u) - 1u, x1 = c.x, x2 = min(c.x + 1u, last.x), x3 = min(c.x + 2u, last.x);
    const uint base = id.z * pc.coarse_width * pc.coarse_height;
    const uint y0 = max(c.y, 1u) - 1u, y1 = c.y, y2 = min(c.y + 1u, last.y), y3 = min(c.y + 2u, last.y);
    vec4 a0, a1, a2, a3, b0, b1, b2, b3, d0, d1, d2, d3, e0, e1, e2, e3;
    across(base + y0 * pc.coarse_width, x0, x1, x2, x3, a0, a1, a2, a3);
    across(base + y1 * pc.coarse_width, x0, x1, x2, x3, b0, b1, b2, b3);
    across(base + y2 * pc.coarse_width, x0, x1, x2, x3, d0, d1, d2, d3);
    across(base + y3 * pc.coarse_width, x0, x1, x2, x3, e0, e1, e2, e3);
    // Fine rows 2Y … 2Y+3 from the four interpolated coarse rows Y−1 … Y+2.
    const uvec2 f = 2u * c;
    const uint fine_base = id.z * pc.fine_width * pc.fine_height;
    fill(f.x, f.y, fine_base, 0.25 * a0 + 0.75 * b0);
    fill(f.x + 1u, f.y, fine_base, 0.25 * a1 + 0.75 * b1);
    fill(f.x + 2u, f.y, fine_base, 0.25 * a2 + 0.75 * b2);
    fill(f.x + 3u, f.y, fine_base, 0.25 * a3 + 0.75 * b3);
    fill(f.x, f.y + 1u, fine_base, 0.75 * b0 + 0.25 * d0);
    fill(f.x + 1u, f.y + 1u, fine_base, 0.75 * b1 + 0.25 * d1);
    fill(f.x + 2u, f.y + 1u, fine_base, 0.75 * b2 + 0.25 * d2);
    fill(f.x + 3u, f.y + 1u, fine_base, 0.75 * b3 + 0.25 * d3);
    fill(f.x, f.y + 2u, fine_base, 0.25 * b0 + 0.75 * d0);
    fill(f.x + 1u, f.y + 2u, fine_base, 0.25 * b1 + 0.75 * d1);
    fill(f.x + 2u, f.y + 2u, fine_base, 0.25 * b2 + 0.75 * d2);
    fill(f.x + 3u, f.y + 2u, fine_base, 0.25 * b3 + 0.75 * d3);
    fill(f.x, f.y + 3u, fine_base, 0.75 * d0 + 0.25 * e0);
    fill(f.x + 1u, f.y + 3u, fine_base, 0.75 * d1 + 0.25 * e1);
    fill(f.x + 2u, f.y + 3u, fine_base, 0.75 * d2 + 0.25 * e2);
    fill(f.x + 3u, f.y + 3u, fine_base, 0.75 * d3 + 0.25 * e3);
}
