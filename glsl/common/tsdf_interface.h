// Records shared by compute/tsdf, compute/mesh and glsl/tsdf, glsl/mesh: the voxel-hashed TSDF's
// layout, its counters and the push constants of its passes.
//
// The volume is a hash table of voxel blocks (HEADON_TSDF_BLOCK³ voxels each). A block's integer
// coordinate b covers voxels 8b … 8b+7 on each axis; voxel v has its centre at (v + 0.5)·voxel_size
// in world coordinates (metres). Block coordinates are packed into one 32-bit key, 10 bits per axis
// biased by 512, so a volume spans 1024 blocks per axis (33 m at 4 mm voxels).
// Buffers: keys[slot], values[slot] (block index; open addressing, linear probing); blocks[index]
// (ivec4: the block coordinate); stamps[index] (frame that last touched it); touched[] (blocks the
// current frame's allocation touched, once each); voxels[index·512 + x + 8y + 64z] (vec2: tsdf in
// [−1, 1], weight; weight 0 = never observed); colours[same] (RGBA8, optional).
#ifndef HEADON_TSDF_INTERFACE_H
#define HEADON_TSDF_INTERFACE_H
#include "common/shared_types.h"

#define HEADON_TSDF_BLOCK 8
#define HEADON_TSDF_BLOCK_VOXELS 512
#define HEADON_TSDF_EMPTY 0xFFFFFFFFu
#define HEADON_TSDF_KEY_BIAS 512
#define HEADON_TSDF_MAX_PROBES 64
// Raycast intervals are kept per tile of this many pixels squared.
#define HEADON_TSDF_TILE 16
#define HEADON_TSDF_MAX_STEPS 256

// Overflow bits of TsdfCounters::overflow.
#define HEADON_TSDF_OVERFLOW_BLOCKS 1u  // more blocks than the capacity
#define HEADON_TSDF_OVERFLOW_PROBES 2u  // the hash table is too full to place a key
#define HEADON_TSDF_OVERFLOW_RANGE 4u   // a point outside the 1024³-block range (ignored, not fatal)

HEADON_SHADER_NAMESPACE_BEGIN

struct TsdfCounters {
    uint blocks;    // blocks allocated so far
    uint touched;   // blocks touched by the last allocation
    uint overflow;  // HEADON_TSDF_OVERFLOW_* bits, sticky
    uint pad0;
};
HEADON_CHECK_SIZE(TsdfCounters, 16);

// One push record for every TSDF pass.
// allocate / integrate: pose = world_from_reference; the frame's pose is pose · reference_from_frame,
// where reference_from_frame is the mat4 at the start of the pose buffer (an IcpState, so ICP's
// result feeds fusion without a CPU round trip).
// interval / raycast: pose = camera_from_world of the view.
struct TsdfPush {
    mat4 pose;
    vec4 intrinsics;  // fx, fy, cx, cy (pixel centres at +0.5)
    uint width;
    uint height;
    float voxel_size;
    float truncation;  // metres
    float max_weight;
    float depth_min;   // allocate/integrate: depth samples outside [min, max] are ignored; raycast: near
    float depth_max;
    uint frame;        // stamp of this frame (≥ 1)
    uint slot_mask;    // table slots − 1 (a power of two)
    uint max_blocks;
    uint invocations;  // of a strided dispatch
    uint flags;        // bit 0: colour
};
HEADON_CHECK_SIZE(TsdfPush, 128);
HEADON_CHECK_OFFSET(TsdfPush, intrinsics, 64);

// Marching cubes (compute/mesh): counters of the extracted mesh.
struct MeshCounters {
    uint vertices;
    uint triangles;
    uint overflow;  // 1: more vertices than capacity, 2: more triangles
    uint pad0;
};
HEADON_CHECK_SIZE(MeshCounters, 16);

struct MeshPush {
    float voxel_size;
    float min_weight;  // corners with weight below this count as unobserved
    uint slot_mask;
    uint invocations;
    uint max_vertices;
    uint max_triangles;
    uint flags;            // bit 0: colour
    uint max_blocks_hint;  // the volume's capacity: blocks beyond it are not read
};
HEADON_CHECK_SIZE(MeshPush, 32);

HEADON_SHADER_NAMESPACE_END

#endif
