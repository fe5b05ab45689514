#version 460
// The baseline of paper Fig. 10: the deformed proxy drawn with its fused vertex colours (the raster
// pass's triangle ids and barycentrics, colours interpolated), over the background plate where the
// proxy does not cover. CPU reference: vbr::reference::baseline (compute/vbr/vbr_reference.h).
#include "common/raster_interface.h"
#include "common/vbr_interface.h"

layout(local_size_x = HEADON_VBR_GROUP, local_size_y = HEADON_VBR_GROUP, local_size_z = 1) in;
layout(r32ui, binding = 0) readonly uniform uimage2D triangle_ids;
layout(rg32f, binding = 1) readonly uniform image2D barycentrics;
layout(std430, binding = 2) readonly buffer Triangles { uvec4 triangles[]; };
layout(std430, binding = 3) readonly buffer Colours { uint colours[]; };  // packed RGBA8 per vertex
layout(std430, binding = 4) readonly buffer Background { uint background[]; };
layout(std430, binding = 5) writeonly buffer Output { uint result[]; };
layout(push_constant) uniform PushBlock { VbrImagePush pc; };

void main() {
    const uvec2 xy = gl_GlobalInvocationID.xy;
    if (xy.x >= pc.width || xy.y >= pc.height) return;
    const uint pixel = xy.y * pc.width + xy.x;
    const uint id = imageLoad(triangle_ids, ivec2(xy)).r;
    if (id == HEADON_RASTER_EMPTY_TRIANGLE) {
        result[pixel] = background[pixel] | 0xff000000u;
        return;
    }
    const uvec4 t = triangles[id];
    const vec2 b = imageLoad(barycentrics, ivec2(xy)).xy;
    const vec4 c = (1.0 - b.x - b.y) * unpackUnorm4x8(colours[t.x]) + b.x * unpackUnorm4x8(colours[t.y]) +
                   b.y * unpackUnorm4x8(colours[t.z]);
    result[pixel] = packUnorm4x8(vec4(clamp(c.rgb, 0.0, 1.0), 1.0));
}
