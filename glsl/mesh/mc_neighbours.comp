#version 460
// mesh.neighbours: for every allocated block, the indices of the blocks at offsets o ∈ {0,1}³
// (neighbours[8·block + o.x + 2·o.y + 4·o.z]; HEADON_TSDF_EMPTY where none), so that
// mesh.vertices and mesh.triangles reach a neighbouring block's voxels with one load instead of a
// hash probe loop per voxel, which on lavapipe every lane of a vector walks whenever one lane needs
// it. Pure lookup: the result is that of lookup_block (tsdf/hash.glsl). It also clears each block's
// surface flag, which mesh.vertices sets.
#include "common/tsdf_interface.h"

layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Keys { uint keys[]; };
layout(std430, binding = 1) readonly buffer Values { uint values[]; };
layout(std430, binding = 2) readonly buffer TsdfCountersBuffer { TsdfCounters tsdf_counters; };
layout(std430, binding = 3) readonly buffer Blocks { ivec4 blocks[]; };
layout(std430, binding = 4) writeonly buffer Neighbours { uint neighbours[]; };
layout(std430, binding = 5) writeonly buffer Surface { uint surface[]; };
layout(push_constant) uniform PushBlock { MeshPush pc; };

#include "tsdf/hash.glsl"

void main() {
    uint total = min(tsdf_counters.blocks, uint(pc.max_blocks_hint)) * 8u;
    for (uint i = gl_GlobalInvocationID.x; i < total; i += pc.invocations) {
        uint block = i >> 3;
        uint c = i & 7u;
        ivec3 o = ivec3(c & 1u, (c >> 1) & 1u, c >> 2);
        neighbours[i] = c == 0u ? block : lookup_block(blocks[block].xyz + o, pc.slot_mask);
        if (c == 0u) surface[block] = 0u;
    }
}
