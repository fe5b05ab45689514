// Records shared by compute/transfer and glsl/transfer: the face model's expression displacements
// carried over onto the proxy (issue 9 item 4). The posed model surface is searched through a
// uniform grid over its vertices (ProxyGridInfo, the same cell lists as the face fit's), then the
// closest point is taken on the triangles around the nearest vertex.
#ifndef HEADON_TRANSFER_INTERFACE_H
#define HEADON_TRANSFER_INTERFACE_H
#include "common/facefit_interface.h"
#include "common/shared_types.h"

#define HEADON_TRANSFER_WORKGROUP 64

// TransferCorrespondence.status bits.
#define HEADON_TRANSFER_FOUND 1u   // a model vertex within the search radius: triangle and point are set
#define HEADON_TRANSFER_KEPT 2u    // the closest point is within max_distance_m and the normals agree
#define HEADON_TRANSFER_REGION 4u  // kept, on a triangle of the transfer region (its deltas are carried)

// Closest points on a vertex's triangles closer than this to each other count as one: the earlier
// triangle wins. Where the closest point is the shared vertex or edge itself every triangle there
// gives it, and float rounding (~1e-7 m at 0.8 m) must not pick the triangle (whose normal and
// region decide the match) differently from the double reference.
#define HEADON_TRANSFER_TIE_M 1e-6

// Surface triangle flags (the w of each triangle's uvec4).
#define HEADON_TRANSFER_TRIANGLE_IN_REGION 1u

HEADON_SHADER_NAMESPACE_BEGIN

// Per proxy vertex: the closest point on the posed model surface.
struct TransferCorrespondence {
    vec4 barycentric;  // xyz: weights of the triangle's corners a, b, c; w: distance in metres
    uint triangle;     // index into the surface's triangles
    uint status;       // HEADON_TRANSFER_* bits
    uint pad0, pad1;
};
HEADON_CHECK_SIZE(TransferCorrespondence, 32);

struct TransferCorrespondencePush {
    uint proxy_count;
    float max_distance_m;  // farther closest points are not kept
    float min_normal_cos;  // proxy normal against the triangle's normal
    uint pad0;
};
HEADON_CHECK_SIZE(TransferCorrespondencePush, 16);

struct TransferDeltaPush {
    mat4 rotation;         // model → proxy rotation (the fit's pose without its translation)
    uint proxy_count;
    uint vertex_count;     // render vertices of the model (the delta planes' stride)
    uint first_target;     // the model's first expression target (identity_count)
    uint target_count;     // expressions carried over
};
HEADON_CHECK_SIZE(TransferDeltaPush, 80);

HEADON_SHADER_NAMESPACE_END

#endif
