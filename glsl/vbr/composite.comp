#version 460
// Warping, blending and compositing (paper §5.2): per output pixel and part p, the part's
// retrieved keyframe (colour and alpha matte) sampled where the extended warp field points,
// blended by the parts' feathering masks and composited over the background plate:
//   (c_p, a_p) = bilinear(keyframe_p, pixel + d_p),   m_p = max(mask_p, 0) / Σ_q max(mask_q, 0)
//   A = Σ_p m_p a_p,   out = Σ_p m_p a_p c_p + (1 − A) · background
// (equal part weights where no mask reached the pixel). Bilinear: texel centres at +0.5, clamped to
// the image's edge. Images are packed RGBA8 (R in the low byte), keyframes with their alpha in A.
// CPU reference: vbr::reference::composite (compute/vbr/vbr_reference.h).
#include "common/vbr_interface.h"

layout(local_size_x = HEADON_VBR_GROUP, local_size_y = HEADON_VBR_GROUP, local_size_z = 1) in;
layout(std430, binding = 0) readonly buffer Field { vec4 field[]; };  // extended: dx, dy, mask, confidence
layout(std430, binding = 1) readonly buffer Keyframe0 { uint keyframe0[]; };
layout(std430, binding = 2) readonly buffer Keyframe1 { uint keyframe1[]; };
layout(std430, binding = 3) readonly buffer Keyframe2 { uint keyframe2[]; };
layout(std430, binding = 4) readonly buffer Background { uint background[]; };
layout(std430, binding = 5) writeonly buffer Output { uint result[]; };
layout(push_constant) uniform PushBlock { VbrImagePush pc; };

// The four texel indices and weights of a bilinear lookup at `position` (pixel units).
void bilinear_taps(vec2 position, out uvec4 taps, out vec4 w) {
    const vec2 t = position - 0.5;
    const vec2 base = floor(t);
    const vec2 f = t - base;
    const ivec2 hi = ivec2(pc.width, pc.height) - 1;
    const ivec2 i0 = clamp(ivec2(base), ivec2(0), hi), i1 = clamp(ivec2(base) + 1, ivec2(0), hi);
    taps = uvec4(i0.y * pc.width + i0.x, i0.y * pc.width + i1.x, i1.y * pc.width + i0.x, i1.y * pc.width + i1.x);
    w = vec4((1.0 - f.x) * (1.0 - f.y), f.x * (1.0 - f.y), (1.0 - f.x) * f.y, f.x * f.y);
}

#define SAMPLE(image, taps, w)                                                                  \
    (w.x * unpackUnorm4x8(image[taps.x]) + w.y * unpackUnorm4x8(image[taps.y]) +                \
     w.z * unpackUnorm4x8(image[taps.z]) + w.w * unpackUnorm4x8(image[taps.w]))

void main() {
    const uvec2 xy = gl_GlobalInvocationID.xy;
    if (xy.x >= pc.width || xy.y >= pc.height) return;
    const uint pixel = xy.y * pc.width + xy.x;
    const uint plane = pc.width * pc.height;
    const vec2 centre = vec2(xy) + 0.5;
    const vec4 f0 = field[pixel], f1 = field[plane + pixel], f2 = field[2u * plane + pixel];
    vec3 m = max(vec3(f0.z, f1.z, f2.z), vec3(0.0));
    const float total = m.x + m.y + m.z;
    m = total > 1e-6 ? m / total : vec3(1.0 / 3.0);
    uvec4 taps;
    vec4 w;
    bilinear_taps(centre + f0.xy, taps, w);
    const vec4 s0 = SAMPLE(keyframe0, taps, w);
    bilinear_taps(centre + f1.xy, taps, w);
    const vec4 s1 = SAMPLE(keyframe1, taps, w);
    bilinear_taps(centre + f2.xy, taps, w);
    const vec4 s2 = SAMPLE(keyframe2, taps, w);
    const float a0 = m.x * s0.a, a1 = m.y * s1.a, a2 = m.z * s2.a;
    const float coverage = a0 + a1 + a2;
    const vec3 colour = a0 * s0.rgb + a1 * s1.rgb + a2 * s2.rgb + (1.0 - coverage) * unpackUnorm4x8(background[pixel]).rgb;
    result[pixel] = packUnorm4x8(vec4(clamp(colour, 0.0, 1.0), 1.0));
}
