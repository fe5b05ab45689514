// Reenactment (compute/reenact): the mouth warp's push constants. Shared by C++ and GLSL.
#ifndef HEADON_REENACT_INTERFACE_H
#define HEADON_REENACT_INTERFACE_H

#include "common/shared_types.h"

HEADON_SHADER_NAMESPACE_BEGIN

// (Read from a storage buffer: larger than the 128 bytes of push constants.)
// The mouth interior as a fan of 8 triangles about its centre: the inner-lip polygon (iBUG 60–67)
// in the output (target) and in the source image, pixels, centres at +0.5, both already enlarged
// about their centres (compute/reenact/mouth_warp.h). Triangle k is (centre, p_k, p_(k+1) mod 8).
struct MouthWarpGeometry {
    vec4 target[4];   // 8 points: xy, zw
    vec4 source[4];
    vec4 centres;     // xy: the target polygon's centre, zw: the source's
    vec4 inner;       // x: 1 / enlargement (u + v below it: inside the polygon as detected), yzw: 0
    uint width;       // output size (RGBA8 words)
    uint height;
    uint source_width;
    uint source_height;
    uint box_x;       // the target polygon's bounding box: the dispatch covers only it
    uint box_y;
    uint box_w;
    uint box_h;
};
HEADON_CHECK_SIZE(MouthWarpGeometry, 192);
HEADON_CHECK_OFFSET(MouthWarpGeometry, width, 160);

HEADON_SHADER_NAMESPACE_END

#endif
