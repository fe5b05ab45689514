#version 460
// RGBA8 colour → intensity in [0, 1] (Rec. 601 luma). CPU reference: depth::reference::intensity.
//
// Fast on lavapipe (docs/performance.md): each invocation converts 8 neighbouring pixels, read and written
// as 16-byte chunks (4 accesses instead of 16): 1.05 → 0.41 ms at 640×480. Needs width % 8 == 0
// (checked on the host).
#include "common/depth_interface.h"

layout(local_size_x = 64, local_size_y = 1, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Color { uvec4 rgba[]; };       // 4 pixels per element
layout(std430, binding = 1) writeonly buffer Intensity { vec4 intensity[]; };  // 4 pixels per element
layout(push_constant) uniform PushBlock { ImagePush pc; };

float luma(uint rgba8) {
    vec4 c = unpackUnorm4x8(rgba8);
    return 0.299 * c.r + 0.587 * c.g + 0.114 * c.b;
}

vec4 luma4(uvec4 chunk) { return vec4(luma(chunk.x), luma(chunk.y), luma(chunk.z), luma(chunk.w)); }

void main() {
    const uint id = gl_GlobalInvocationID.x;
    if (id >= pc.out_width * pc.out_height / 8u) return;
    intensity[2u * id] = luma4(rgba[2u * id]);
    intensity[2u * id + 1u] = luma4(rgba[2u * id + 1u]);
}
