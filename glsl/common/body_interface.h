// Layouts and push constants shared by compute/body and glsl/body (the rig's deformation).
#ifndef HEADON_BODY_INTERFACE_H
#define HEADON_BODY_INTERFACE_H
#include "common/shared_types.h"

#define HEADON_BODY_WORKGROUP 64

HEADON_SHADER_NAMESPACE_BEGIN

// One frame's rig parameters: the joints' local rotations (axis-angle in xyz, in the rest frame's
// axes, about the joints' rest positions) chained torso → neck → head, then `root` (the torso's
// rigid motion into the camera). Joint rest positions travel with the pose so that the skin kernel
// reads every uniform value from one buffer.
struct BodyPose {
    mat4 root;
    vec4 rotations[3];  // torso, neck, head; w unused
    vec4 joints[3];     // rest positions, proxy space; w unused
};
HEADON_CHECK_SIZE(BodyPose, 160);

struct BodyMorphPush {
    uint sparse_count;  // proxy vertices the morph targets move
    uint target_count;
    uint pad0, pad1;
};
HEADON_CHECK_SIZE(BodyMorphPush, 16);

struct BodySkinPush {
    uint vertex_count;
    uint pad0, pad1, pad2;
};
HEADON_CHECK_SIZE(BodySkinPush, 16);

HEADON_SHADER_NAMESPACE_END

#endif
