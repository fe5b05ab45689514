// The eye warp's geometry (compute/reenact/eye_warp.h), read from a storage buffer (larger than the
// 128 bytes of push constants every device has). Shared by C++ and GLSL.
#ifndef HEADON_EYE_WARP_INTERFACE_H
#define HEADON_EYE_WARP_INTERFACE_H

#include "common/shared_types.h"

HEADON_SHADER_NAMESPACE_BEGIN

struct EyeWarpGeometry {
    // Rows of the 3 × 3 homography from an output pixel (u, v, 1) (u = x + 0.5) to the crop plane's
    // (s·λ, t·λ, λ): s, t crop pixels with pixel i's centre at s = i + 0.5, λ = 1 / depth > 0 in
    // front of the camera. xyz used, w = 0.
    vec4 crop_from_pixel[3];
    // The two lid polygons, iBUG 36–41 then 42–47, output pixels: point k is eyes[k/2].xy (k even)
    // or .zw (k odd). Already opened to the minimum height (eye_warp.h), not yet enlarged.
    vec4 eyes[6];
    vec4 centres;          // xy: polygon 36–41's centre, zw: 42–47's; each is enlarged about its own
    vec4 enlarge;          // x: the copied core's factor, y: the mixed band's outer factor (≥ x)
    uint width;            // the output frame (RGBA8 words, float mask)
    uint height;
    uint crop_width;       // one class texture, RGBA8 words, row-major; class c at c·w·h
    uint crop_height;
    uint box_x;            // the Poisson window: every pixel of it is written, nothing else
    uint box_y;
    uint box_w;
    uint box_h;
    uint class_current;    // texture indices into the class buffer
    uint class_previous;
    float weight_current;  // the temporal blend: weight·current + (1 − weight)·previous
    uint pad0;
};
HEADON_CHECK_SIZE(EyeWarpGeometry, 224);
HEADON_CHECK_OFFSET(EyeWarpGeometry, width, 176);

HEADON_SHADER_NAMESPACE_END

#endif
