#version 460
// Pull of the push–pull field extension: coarse pixel (X, Y) of every layer from its 2×2 children,
// v = Σ w·v / Σ w, w = min(1, Σ w). Specification: compute/vbr/field_extension.h; CPU reference:
// vbr::reference::pull_levels. One invocation per coarse pixel, layer in z.
#include "common/vbr_field_interface.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Fine { vec4 fine[]; };
layout(std430, binding = 1) writeonly buffer Coarse { vec4 coarse[]; };
layout(push_constant) uniform PushBlock { FieldLevelPush pc; };

void main() {
    const uvec3 id = gl_GlobalInvocationID;
    if (id.x >= pc.coarse_width || id.y >= pc.coarse_height) return;
    // Children outside an odd border are read clamped (in bounds) and weighted 0, not branched on.
    const uint x0 = 2u * id.x, y0 = 2u * id.y;
    const uint x1 = min(x0 + 1u, pc.fine_width - 1u), y1 = min(y0 + 1u, pc.fine_height - 1u);
    const float in_x = float(x0 + 1u < pc.fine_width), in_y = float(y0 + 1u < pc.fine_height);
    const uint layer = id.z * pc.fine_width * pc.fine_height;
    const vec4 c00 = fine[layer + y0 * pc.fine_width + x0], c10 = fine[layer + y0 * pc.fine_width + x1];
    const vec4 c01 = fine[layer + y1 * pc.fine_width + x0], c11 = fine[layer + y1 * pc.fine_width + x1];
    const vec4 w = clamp(vec4(c00.w, c10.w, c01.w, c11.w), 0.0, 1.0) * vec4(1.0, in_x, in_y, in_x * in_y);
    // w·v, with 0 (not 0·NaN) where w = 0: an unknown pixel's value may be anything.
    const vec3 s = ((mix(vec3(0.0), w.x * c00.xyz, bvec3(w.x > 0.0)) + mix(vec3(0.0), w.y * c10.xyz, bvec3(w.y > 0.0))) +
                    mix(vec3(0.0), w.z * c01.xyz, bvec3(w.z > 0.0))) + mix(vec3(0.0), w.w * c11.xyz, bvec3(w.w > 0.0));
    const float sum = ((w.x + w.y) + w.z) + w.w;
    coarse[id.z * pc.coarse_width * pc.coarse_height + id.y * pc.coarse_width + id.x] =
        sum > 0.0 ? vec4(s / sum, min(sum, 1.0)) : vec4(0.0);
}
