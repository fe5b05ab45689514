#version 460
// Push of the push–pull field extension: F = w·v + (1 − w)·up(F_coarser), F.w = up(F_coarser).w, with
// up() bilinear at the fine pixel's centre, coarse indices clamped to the edge. Specification:
// compute/vbr/field_extension.h; CPU reference: vbr::reference::extend_field. One invocation per
// fine pixel, layer in z.
#include "common/vbr_field_interface.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Pulled { vec4 pulled[]; };   // P_l
layout(std430, binding = 1) readonly buffer Coarser { vec4 coarser[]; }; // F_{l+1} (or P_L)
layout(std430, binding = 2) writeonly buffer Filled { vec4 filled[]; };  // F_l
layout(push_constant) uniform PushBlock { FieldLevelPush pc; };

// The coarser level as F: the last pulled level counts as fully known wherever anything was.
vec4 coarse_at(uint base, uint x, uint y) {
    const vec4 c = coarser[base + y * pc.coarse_width + x];
    return pc.coarse_is_top != 0u ? vec4(c.xyz, float(c.w > 0.0)) : c;
}

void main() {
    const uvec3 id = gl_GlobalInvocationID;
    if (id.x >= pc.fine_width || id.y >= pc.fine_height) return;
    // u = x/2 − 1/4: lower index (x − 1) >> 1, weight of the upper one 3/4 for even x, 1/4 for odd.
    const ivec2 lower = (ivec2(id.xy) - 1) >> 1;
    const vec2 f = mix(vec2(0.75), vec2(0.25), bvec2(id.x & 1u, id.y & 1u));
    const ivec2 last = ivec2(pc.coarse_width, pc.coarse_height) - 1;
    const uvec2 i0 = uvec2(clamp(lower, ivec2(0), last)), i1 = uvec2(clamp(lower + 1, ivec2(0), last));
    const uint base = id.z * pc.coarse_width * pc.coarse_height;
    const vec4 top = (1.0 - f.x) * coarse_at(base, i0.x, i0.y) + f.x * coarse_at(base, i1.x, i0.y);
    const vec4 bottom = (1.0 - f.x) * coarse_at(base, i0.x, i1.y) + f.x * coarse_at(base, i1.x, i1.y);
    const vec4 up = (1.0 - f.y) * top + f.y * bottom;

    const uint pixel = id.z * pc.fine_width * pc.fine_height + id.y * pc.fine_width + id.x;
    const vec4 own = pulled[pixel];
    const float w = clamp(own.w, 0.0, 1.0);
    // A known pixel (w = 1) keeps its value exactly: 1·v + 0·up.
    filled[pixel] = vec4(mix(vec3(0.0), w * own.xyz, bvec3(w > 0.0)) + (1.0 - w) * up.xyz, up.w);
}
