#version 460
// 2×2 box downsampling of intensity. CPU reference: depth::reference::downsample_intensity.
//
// Fast on lavapipe (docs/performance.md): each invocation makes 4 neighbouring output pixels from two
// 16-byte chunks of each of its two input rows (5 accesses instead of 20): 0.49 → 0.28 ms from
// 640×480. Needs the output width % 4 == 0 (checked on the host).
#include "common/depth_interface.h"

layout(local_size_x = 64, local_size_y = 1, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer In { vec4 fine[]; };     // 4 pixels per element
layout(std430, binding = 1) writeonly buffer Out { vec4 coarse[]; };  // 4 pixels per element
layout(push_constant) uniform PushBlock { ImagePush pc; };

// Sums in the order the one-pixel kernel used: (x, y) + (x+1, y) + (x, y+1) + (x+1, y+1).
vec2 box(vec4 top, vec4 bottom) { return 0.25 * (top.xz + top.yw + bottom.xz + bottom.yw); }

void main() {
    const uint chunks = pc.out_width / 4u;
    const uint id = gl_GlobalInvocationID.x;
    if (id >= chunks * pc.out_height) return;
    const uint c = id % chunks, y = id / chunks;
    const uint top = 2u * y * (pc.in_width / 4u) + 2u * c, bottom = top + pc.in_width / 4u;
    coarse[id] = vec4(box(fine[top], fine[bottom]), box(fine[top + 1u], fine[bottom + 1u]));
}
