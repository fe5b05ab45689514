// Layouts and push constants shared by compute/face and glsl/face (blendshapes and normals).
#ifndef HEADON_FACE_INTERFACE_H
#define HEADON_FACE_INTERFACE_H
#include "common/shared_types.h"

// Morph targets are evaluated in groups of 8. For each group and axis a render vertex has one
// uvec4 of 8 snorm16 values (word k holds targets 8g+2k in its low and 8g+2k+1 in its high half,
// as unpackSnorm2x16 reads them), stored plane-major so that neighbouring invocations read
// neighbouring 16-byte chunks:  deltas[(group · 3 + axis) · vertex_count + vertex].
// The kernel is unrolled over a fixed number of groups (no loop, no branch before the loads: on
// lavapipe the coefficient loads then stay scalar, docs/performance.md); models with fewer targets are
// padded with zero deltas and zero coefficients.
#define HEADON_FACE_TARGETS_PER_GROUP 8
#define HEADON_FACE_GROUPS 20
#define HEADON_FACE_MAX_TARGETS (HEADON_FACE_TARGETS_PER_GROUP * HEADON_FACE_GROUPS)
#define HEADON_FACE_WORKGROUP 64
// face/blendshapes_window evaluates this many groups from BlendshapePush::first_group on, over a
// base mesh holding the targets before them (a tracker's fixed identity).
#define HEADON_FACE_WINDOW_GROUPS 8

HEADON_SHADER_NAMESPACE_BEGIN

struct BlendshapePush {
    uint vertex_count;
    uint first_group;  // face/blendshapes_window only
    uint pad0, pad1;
};
HEADON_CHECK_SIZE(BlendshapePush, 16);

struct FaceTrianglePush {
    uint triangle_count;
    uint pad0, pad1, pad2;
};
HEADON_CHECK_SIZE(FaceTrianglePush, 16);

struct FaceNormalPush {
    uint vertex_count;
    uint pad0, pad1, pad2;
};
HEADON_CHECK_SIZE(FaceNormalPush, 16);

HEADON_SHADER_NAMESPACE_END

#endif
