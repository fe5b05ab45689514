#version 460
// mesh.triangles: every voxel is the lower corner of one cube (corners: its centre and the next
// seven voxel centres). Where all eight corners are observed, the cube's inside/outside pattern
// selects its triangles from the case table (compute/mesh/mc_table.h), each corner of a triangle
// being the vertex mesh.vertices placed on that grid edge, found through the edge's owner voxel.
// CPU reference: mc_reference.cpp.
#include "common/tsdf_interface.h"

layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Keys { uint keys[]; };
layout(std430, binding = 1) readonly buffer Values { uint values[]; };
layout(std430, binding = 2) readonly buffer TsdfCountersBuffer { TsdfCounters tsdf_counters; };
layout(std430, binding = 3) readonly buffer Blocks { ivec4 blocks[]; };
layout(std430, binding = 4) readonly buffer Voxels { vec2 voxels[]; };
layout(std430, binding = 5) readonly buffer Table { int table[]; };
layout(std430, binding = 6) buffer Counters { MeshCounters counters; };
layout(std430, binding = 7) readonly buffer EdgeVertex { uint edge_vertex[]; };
layout(std430, binding = 8) writeonly buffer Triangles { uvec4 triangles[]; };
layout(std430, binding = 9) readonly buffer Neighbours { uint neighbours[]; };  // mesh.vertices
layout(std430, binding = 10) readonly buffer Surface { uint surface[]; };        // mesh.vertices
layout(push_constant) uniform PushBlock { MeshPush pc; };

#include "tsdf/hash.glsl"

// Block index of voxel + o (o ∈ {0,1}³) given the voxel's own block: one load from the table
// mesh.vertices wrote, no hash probe.
uint block_at(ivec3 voxel, ivec3 o, uint block) {
    uvec3 d = uvec3(block_of(voxel + o) - block_of(voxel));
    return neighbours[block * 8u + d.x + 2u * d.y + 4u * d.z];
}

void main() {
    // One workgroup sweeps one block at a time, so the block, its coordinate and its neighbours are
    // workgroup-uniform: lavapipe loads them once instead of gathering them per lane.
    uint used = min(tsdf_counters.blocks, uint(pc.max_blocks_hint));
    for (uint block = gl_WorkGroupID.x; block < used; block += gl_NumWorkGroups.x) {
        // A cube with triangles has an edge with a vertex, owned by one of its corners, which lie in
        // this block or its seven upper neighbours: where none of them has a vertex, skip the block.
        bool near_surface = false;
        for (uint c = 0u; c < 8u; ++c) {
            uint n = neighbours[block * 8u + c];
            near_surface = near_surface || (n != HEADON_TSDF_EMPTY && surface[n] != 0u);
        }
        if (!near_surface) continue;
        ivec3 origin = blocks[block].xyz * 8;
        for (uint v = gl_LocalInvocationID.x; v < 512u; v += gl_WorkGroupSize.x) {
            uint i = block * 512u + v;
            ivec3 voxel = origin + ivec3(v & 7u, (v >> 3) & 7u, v >> 6);
            uint pattern = 0u;
            bool observed = true;
            for (int c = 0; c < 8; ++c) {
                ivec3 o = ivec3(c & 1, (c >> 1) & 1, c >> 2);
                uint b = block_at(voxel, o, block);
                vec2 value = b == HEADON_TSDF_EMPTY ? vec2(0.0) : voxels[b * 512u + local_index(voxel + o)];
                observed = observed && value.y >= pc.min_weight;
                pattern |= uint(value.x < 0.0) << uint(c);
            }
            if (!observed || pattern == 0u || pattern == 255u) continue;
            int count = 0;
            while (count < 5 && table[pattern * 16u + uint(count) * 3u] >= 0) ++count;
            uint first = atomicAdd(counters.triangles, uint(count));
            for (int t = 0; t < count; ++t) {
                uvec3 ids;
                for (int j = 0; j < 3; ++j) {
                    int e = table[pattern * 16u + uint(t * 3 + j)];
                    int axis = e / 4;
                    ivec3 o = ivec3(0);
                    o[(axis + 1) % 3] = e & 1;
                    o[(axis + 2) % 3] = (e >> 1) & 1;
                    uint b = block_at(voxel, o, block);
                    ids[j] = b == HEADON_TSDF_EMPTY ? HEADON_TSDF_EMPTY : edge_vertex[(b * 512u + local_index(voxel + o)) * 3u + uint(axis)];
                }
                uint slot = first + uint(t);
                if (slot >= pc.max_triangles) {
                    atomicOr(counters.overflow, 2u);
                } else {
                    triangles[slot] = uvec4(ids, 0u);
                }
            }
        }
    }
}
