#version 460
// Packed RGBA8 texels (R in the low byte, row-major) → an RGBA8 storage image, once per texture
// (compute/raster/raster_passes.h, add_texture_upload): the frame graph has no buffer-to-image
// copy, and a persistent texture is written once and then only sampled.
#include "common/raster_interface.h"

layout(local_size_x = HEADON_RASTER_UPLOAD_GROUP, local_size_y = HEADON_RASTER_UPLOAD_GROUP) in;
layout(std430, binding = 0) readonly buffer Texels { uint texels[]; };
layout(binding = 1, rgba8) uniform writeonly image2D target;
layout(push_constant) uniform PushBlock { TextureUploadPush pc; };

void main() {
    const uvec2 p = gl_GlobalInvocationID.xy;
    if (p.x >= pc.width || p.y >= pc.height) return;
    imageStore(target, ivec2(p), unpackUnorm4x8(texels[p.y * pc.width + p.x]));
}
