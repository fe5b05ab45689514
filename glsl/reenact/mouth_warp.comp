#version 460
// The source's mouth interior carried into the output frame (compute/reenact/mouth_warp.h): each
// output pixel of the target's inner-lip fan is mapped, by its barycentric coordinates in its fan
// triangle, to the same place of the source's fan, and the source colour is read there bilinearly.
// Out: per output pixel an RGBA8 word, alpha 255 inside the fan, 0 outside, and the Poisson mask:
// 1 inside the inner lips as detected (copied: the teeth keep the source's gradients), 0.5 in the
// band the enlargement adds (mixed: the lips keep the stronger gradients, the target's), 0 outside.
// One invocation per pixel of the fan's bounding box; every other pixel is written 0 by the clear
// that precedes the pass.
#include "common/reenact_interface.h"

layout(local_size_x = 8, local_size_y = 8) in;
// The geometry is 176 bytes, more than the 128 of push constants every device has: a buffer.
layout(std430, binding = 0) readonly buffer Geometry { MouthWarpGeometry pc; };
layout(std430, binding = 1) readonly buffer Source { uint source_words[]; };
layout(std430, binding = 2) writeonly buffer Warped { uint warped[]; };
layout(std430, binding = 3) writeonly buffer Mask { float mask[]; };

vec2 corner(const bool target, uint k) {
    const vec4 pair = target ? pc.target[(k & 7u) >> 1] : pc.source[(k & 7u) >> 1];
    return (k & 1u) == 0u ? pair.xy : pair.zw;
}

vec3 unpack(uint w) { return vec3(float(w & 255u), float((w >> 8) & 255u), float((w >> 16) & 255u)); }

vec3 fetch(ivec2 p) {
    p = clamp(p, ivec2(0), ivec2(int(pc.source_width) - 1, int(pc.source_height) - 1));
    return unpack(source_words[uint(p.y) * pc.source_width + uint(p.x)]);
}

void main() {
    const uvec2 local = gl_GlobalInvocationID.xy;
    if (local.x >= pc.box_w || local.y >= pc.box_h) return;
    const uvec2 pixel = uvec2(pc.box_x, pc.box_y) + local;
    if (pixel.x >= pc.width || pixel.y >= pc.height) return;
    const vec2 p = vec2(pixel) + 0.5;
    const vec2 c = pc.centres.xy;
    uint word = 0u;
    float weight = 0.0;
    for (uint k = 0u; k < 8u; ++k) {
        const vec2 a = corner(true, k) - c, b = corner(true, k + 1u) - c, q = p - c;
        const float det = a.x * b.y - a.y * b.x;
        if (abs(det) < 1e-6) continue;
        const float u = (q.x * b.y - q.y * b.x) / det, v = (a.x * q.y - a.y * q.x) / det;
        if (u < 0.0 || v < 0.0 || u + v > 1.0) continue;
        const vec2 s = pc.centres.zw + u * (corner(false, k) - pc.centres.zw) + v * (corner(false, k + 1u) - pc.centres.zw);
        // Bilinear, pixel centres at +0.5.
        const vec2 f = s - 0.5, base = floor(f), t = f - base;
        const ivec2 i = ivec2(base);
        const vec3 colour = mix(mix(fetch(i), fetch(i + ivec2(1, 0)), t.x), mix(fetch(i + ivec2(0, 1)), fetch(i + ivec2(1, 1)), t.x), t.y);
        const uvec3 rgb = uvec3(clamp(round(colour), 0.0, 255.0));
        word = rgb.x | (rgb.y << 8) | (rgb.z << 16) | (255u << 24);
        weight = u + v <= pc.inner.x ? 1.0 : 0.5;
        break;
    }
    warped[pixel.y * pc.width + pixel.x] = word;
    mask[pixel.y * pc.width + pixel.x] = weight;
}
