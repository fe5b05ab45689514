#version 460
// The rig's eye texture carried into the output frame (compute/reenact/eye_warp.h): each pixel of
// the Poisson window is mapped by the homography of the head-fixed crop plane to its place in the
// crop, where the current and the previous class texture are read bilinearly and blended; the
// Poisson mask comes from the two lid polygons: 1 (copied) inside the core, 0.5 (mixed) in the
// band around it, 0 outside, and 0 wherever the ray misses the crop rectangle.
// One invocation per window pixel; every one writes its word and mask. The solve uses values of
// the window only (its setup reads the ring around it for fixed pixels, whose results it drops),
// so no clear pass precedes this one. Buffer reads are what lavapipe pays for (design.md §6): per
// pixel 8 texel reads, and the geometry (the same for every invocation: the homography, then up to
// 4 × 6 polygon edges, only for pixels inside the crop).
#include "reenact/eye_warp_interface.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(std430, binding = 0) readonly buffer Geometry { EyeWarpGeometry pc; };
layout(std430, binding = 1) readonly buffer Textures { uint texels[]; };
layout(std430, binding = 2) writeonly buffer Warped { uint warped[]; };
layout(std430, binding = 3) writeonly buffer Mask { float mask[]; };

vec2 eye_point(uint k) {
    const vec4 pair = pc.eyes[k >> 1];
    return (k & 1u) == 0u ? pair.xy : pair.zw;
}

// Even-odd test of p against polygon `eye` (0 or 1) scaled by `factor` about its centre: the same
// as testing centre + (p − centre) / factor against the polygon itself.
bool inside_eye(vec2 p, uint eye, float factor) {
    const vec2 c = eye == 0u ? pc.centres.xy : pc.centres.zw;
    const vec2 q = c + (p - c) / factor;
    bool inside = false;
    for (uint k = 0u; k < 6u; ++k) {
        const vec2 a = eye_point(6u * eye + k), b = eye_point(6u * eye + (k + 1u) % 6u);
        if ((a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x)) inside = !inside;
    }
    return inside;
}

vec3 unpack(uint w) { return vec3(float(w & 255u), float((w >> 8) & 255u), float((w >> 16) & 255u)); }

vec3 texel(uint base, ivec2 p) {
    p = clamp(p, ivec2(0), ivec2(int(pc.crop_width) - 1, int(pc.crop_height) - 1));
    return unpack(texels[base + uint(p.y) * pc.crop_width + uint(p.x)]);
}

vec3 bilinear(uint cls, vec2 st) {
    const uint base = cls * pc.crop_width * pc.crop_height;
    const vec2 f = st - 0.5, b = floor(f), t = f - b;
    const ivec2 i = ivec2(b);
    return mix(mix(texel(base, i), texel(base, i + ivec2(1, 0)), t.x),
               mix(texel(base, i + ivec2(0, 1)), texel(base, i + ivec2(1, 1)), t.x), t.y);
}

void main() {
    const uvec2 local = gl_GlobalInvocationID.xy;
    if (local.x >= pc.box_w || local.y >= pc.box_h) return;
    const uvec2 pixel = uvec2(pc.box_x, pc.box_y) + local;
    if (pixel.x >= pc.width || pixel.y >= pc.height) return;
    const vec3 uv1 = vec3(vec2(pixel) + 0.5, 1.0);
    const vec3 h = vec3(dot(pc.crop_from_pixel[0].xyz, uv1), dot(pc.crop_from_pixel[1].xyz, uv1),
                        dot(pc.crop_from_pixel[2].xyz, uv1));
    uint word = 0u;
    float m = 0.0;
    if (h.z > 0.0) {
        const vec2 st = h.xy / h.z;
        if (st.x >= 0.0 && st.y >= 0.0 && st.x <= float(pc.crop_width) && st.y <= float(pc.crop_height)) {
            const vec3 colour = mix(bilinear(pc.class_previous, st), bilinear(pc.class_current, st), pc.weight_current);
            const uvec3 rgb = uvec3(clamp(round(colour), 0.0, 255.0));
            word = rgb.x | (rgb.y << 8) | (rgb.z << 16) | (255u << 24);
            const vec2 p = vec2(pixel) + 0.5;
            if (inside_eye(p, 0u, pc.enlarge.x) || inside_eye(p, 1u, pc.enlarge.x)) m = 1.0;
            else if (inside_eye(p, 0u, pc.enlarge.y) || inside_eye(p, 1u, pc.enlarge.y)) m = 0.5;
        }
    }
    const uint i = pixel.y * pc.width + pixel.x;
    warped[i] = word;
    mask[i] = m;
}
