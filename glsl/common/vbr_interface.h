// Layouts and push constants shared by compute/vbr and glsl/vbr (video-based rendering, paper §5.2).
#ifndef HEADON_VBR_INTERFACE_H
#define HEADON_VBR_INTERFACE_H
#include "common/shared_types.h"

#define HEADON_VBR_GROUP 8  // 8 × 8 pixels per workgroup
#define HEADON_VBR_PARTS 3  // torso ("body"), neck, head: io::JointId order

HEADON_SHADER_NAMESPACE_BEGIN

// What the cross-projection needs of the keyframes retrieved for this frame: for part p, the
// keyframe it retrieved has each part j's rest geometry at keyframe_from_rest[3p + j] (that
// keyframe's camera_from_part[j]: proxy space → its colour camera), so a proxy point is found in
// that keyframe by blending the three with the point's skin weights, as the rig itself moves.
struct VbrKeyframePoses {
    mat4 keyframe_from_rest[9];
    vec4 intrinsics;  // the colour camera: fx, fy, cx, cy (pixel centres at +0.5)
};
HEADON_CHECK_SIZE(VbrKeyframePoses, 592);

struct VbrImagePush {
    uint width, height;  // the output (= colour camera) size
    uint pad0, pad1;
};
HEADON_CHECK_SIZE(VbrImagePush, 16);

HEADON_SHADER_NAMESPACE_END

#endif
