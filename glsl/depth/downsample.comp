#version 460
// Depth-aware 2×2 downsampling: averages only samples close to the block's anchor so edges do not
// blur into flying pixels. CPU reference: depth::reference::downsample.
//
// Fast on lavapipe (docs/performance.md): each invocation makes 4 neighbouring output pixels from two
// 16-byte chunks of each of its two input rows (5 accesses instead of 20): 0.53 → 0.31 ms from
// 640×480. Needs the output width % 4 == 0 (checked on the host).
#include "common/depth_interface.h"

layout(local_size_x = 64, local_size_y = 1, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer In { vec4 fine[]; };      // 4 pixels per element
layout(std430, binding = 1) writeonly buffer Out { vec4 coarse[]; };  // 4 pixels per element
layout(push_constant) uniform PushBlock { DownsamplePush pc; };

// Block (a b / c d) with anchor a: the mean of its valid samples within the gate of a, summed in
// row order as the reference does. Weights of 0 or 1 instead of branches (products stay exact).
float block(float a, float b, float c, float d) {
    vec4 s = vec4(a, b, c, d);
    vec4 use = vec4(greaterThan(s, vec4(0.0))) * vec4(lessThanEqual(abs(s - a), vec4(pc.max_depth_difference)));
    float sum = ((s.x * use.x + s.y * use.y) + s.z * use.z) + s.w * use.w;
    return mix(0.0, sum / (use.x + use.y + use.z + use.w), a > 0.0);
}

void main() {
    const uint chunks = pc.out_width / 4u;
    const uint id = gl_GlobalInvocationID.x;
    if (id >= chunks * pc.out_height) return;
    const uint c = id % chunks, y = id / chunks;
    const uint top = 2u * y * (pc.in_width / 4u) + 2u * c, bottom = top + pc.in_width / 4u;
    vec4 t0 = fine[top], t1 = fine[top + 1u], b0 = fine[bottom], b1 = fine[bottom + 1u];
    coarse[id] = vec4(block(t0.x, t0.y, b0.x, b0.y), block(t0.z, t0.w, b0.z, b0.w),
                      block(t1.x, t1.y, b1.x, b1.y), block(t1.z, t1.w, b1.z, b1.w));
}
