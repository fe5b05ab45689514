// The photometric record of a pixel and of its right neighbour, shared by C++ and GLSL so the CPU
// reference decodes exactly what the GPU reads: uvec4 (I(x), I(x+1) as unorm16 | the four gradient
// components ∂I/∂x(x), ∂I/∂y(x), ∂I/∂x(x+1), ∂I/∂y(x+1) as 24-bit fixed point). Intensities are in
// [0, 1] and the gradient (Sobel / 8) in [−0.5, 0.5]; absolute error ≤ 7.7e-6 for an intensity and
// ≤ 1e-7 for a gradient component, inside their conformance tolerances (1e-5).
//
// Why: the hybrid ICP's bilinear sample then gathers two records (rows y0, y0 + 1) instead of four
// intensities and four gradients, and lavapipe pays per gathered load (docs/performance.md).
#ifndef HEADON_PHOTOMETRIC_RECORD_H
#define HEADON_PHOTOMETRIC_RECORD_H
#include "common/shared_types.h"

#ifdef __cplusplus
#include <glm/gtc/packing.hpp>
#define HEADON_FUNCTION inline
#else
#define HEADON_FUNCTION
#endif

HEADON_SHADER_NAMESPACE_BEGIN
#ifdef __cplusplus
using glm::clamp;
using glm::min;
using glm::packUnorm2x16;
using glm::unpackUnorm2x16;
using uvec4 = glm::uvec4;
using vec3 = glm::vec3;
#endif

#define HEADON_GRADIENT_STEPS 16777215.0f  // 2²⁴ − 1

// The min() catches 0.5: (1 · (2²⁴ − 1) + 0.5) rounds to 2²⁴ in float.
HEADON_FUNCTION uint quantise_gradient(float g) {
    return min(uint(clamp(g + 0.5f, 0.0f, 1.0f) * HEADON_GRADIENT_STEPS + 0.5f), 0xFFFFFFu);
}
HEADON_FUNCTION float dequantise_gradient(uint q) { return float(q) * (1.0f / HEADON_GRADIENT_STEPS) - 0.5f; }

// Gradient components a, b, c, d fill the low 24 bits of words y, z, w; d's three bytes their top.
HEADON_FUNCTION uvec4 pack_photometric(float i0, float i1, vec2 g0, vec2 g1) {
    uint a = quantise_gradient(g0.x), b = quantise_gradient(g0.y);
    uint c = quantise_gradient(g1.x), d = quantise_gradient(g1.y);
    return uvec4(packUnorm2x16(vec2(i0, i1)), a | (d << 24u), b | ((d >> 8u) << 24u), c | ((d >> 16u) << 24u));
}

// (I, ∂I/∂x, ∂I/∂y) of the record's pixel and of its right neighbour.
HEADON_FUNCTION vec3 photometric_left(uvec4 r) {
    return vec3(unpackUnorm2x16(r.x).x, dequantise_gradient(r.y & 0xFFFFFFu), dequantise_gradient(r.z & 0xFFFFFFu));
}
HEADON_FUNCTION vec3 photometric_right(uvec4 r) {
    uint d = (r.y >> 24u) | ((r.z >> 24u) << 8u) | ((r.w >> 24u) << 16u);
    return vec3(unpackUnorm2x16(r.x).y, dequantise_gradient(r.w & 0xFFFFFFu), dequantise_gradient(d));
}

HEADON_SHADER_NAMESPACE_END

#endif
