#version 460
// mesh.vertices: every voxel owns the three grid edges from its centre toward +x, +y, +z (to the
// next voxel centre, possibly in a neighbouring block). Where both ends are observed (weight ≥
// min_weight) and the tsdf changes sign (inside: tsdf < 0), the edge gets one vertex — at the linear
// zero crossing, colour interpolated alike — shared by the up to four cubes around the edge, so the
// mesh is welded by construction. CPU reference: mc_reference.cpp.
#include "common/tsdf_interface.h"

layout(local_size_x = 64) in;
layout(constant_id = 0) const bool WITH_COLOR = false;
layout(std430, binding = 0) readonly buffer Keys { uint keys[]; };
layout(std430, binding = 1) readonly buffer Values { uint values[]; };
layout(std430, binding = 2) readonly buffer TsdfCountersBuffer { TsdfCounters tsdf_counters; };
layout(std430, binding = 3) readonly buffer Blocks { ivec4 blocks[]; };
layout(std430, binding = 4) readonly buffer Voxels { vec2 voxels[]; };
layout(std430, binding = 5) readonly buffer Colours { uint colours[]; };
layout(std430, binding = 6) buffer Counters { MeshCounters counters; };
layout(std430, binding = 7) writeonly buffer EdgeVertex { uint edge_vertex[]; };
layout(std430, binding = 8) writeonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 9) writeonly buffer VertexColours { uint vertex_colours[]; };
layout(std430, binding = 10) writeonly buffer VertexKeys { ivec4 vertex_keys[]; };
// For mesh.triangles: the indices of the blocks at offsets o ∈ {0,1}³ of every block
// (neighbours[8·block + o.x + 2·o.y + 4·o.z]; HEADON_TSDF_EMPTY where none), so that it reaches a
// neighbouring block's voxels with one load instead of a hash probe loop per voxel (which on lavapipe
// every lane of a vector walks whenever one lane needs it); and 1 where one of the block's edges has
// a vertex (cleared by mesh.clear), so that it skips blocks no triangle can touch.
layout(std430, binding = 11) writeonly buffer Neighbours { uint neighbours[]; };
layout(std430, binding = 12) writeonly buffer Surface { uint surface[]; };
layout(push_constant) uniform PushBlock { MeshPush pc; };

#include "tsdf/hash.glsl"

void main() {
    // One workgroup sweeps one block at a time, so the block, its coordinate and its neighbours are
    // workgroup-uniform: lavapipe loads them once instead of gathering them per lane.
    uint used = min(tsdf_counters.blocks, uint(pc.max_blocks_hint));
    for (uint block = gl_WorkGroupID.x; block < used; block += gl_NumWorkGroups.x) {
        ivec3 coordinate = blocks[block].xyz;
        ivec3 origin = coordinate * 8;
        // The +x, +y, +z neighbours, looked up once per block (workgroup-uniform).
        uint next_x = lookup_block(coordinate + ivec3(1, 0, 0), pc.slot_mask);
        uint next_y = lookup_block(coordinate + ivec3(0, 1, 0), pc.slot_mask);
        uint next_z = lookup_block(coordinate + ivec3(0, 0, 1), pc.slot_mask);
        uint lane = gl_LocalInvocationID.x;
        if (lane < 8u) {
            ivec3 o = ivec3(lane & 1u, (lane >> 1) & 1u, lane >> 2);
            neighbours[block * 8u + lane] = lane == 0u ? block : lookup_block(coordinate + o, pc.slot_mask);
        }
        for (uint v = gl_LocalInvocationID.x; v < 512u; v += gl_WorkGroupSize.x) {
            uint i = block * 512u + v;
            ivec3 voxel = origin + ivec3(v & 7u, (v >> 3) & 7u, v >> 6);
            vec2 here = voxels[i];
            for (int axis = 0; axis < 3; ++axis) {
                ivec3 other = voxel;
                other[axis] += 1;
                uint next = axis == 0 ? next_x : (axis == 1 ? next_y : next_z);
                uint other_block = (v >> (3u * uint(axis)) & 7u) == 7u ? next : block;
                uint other_index = other_block * 512u + local_index(other);
                vec2 there = other_block == HEADON_TSDF_EMPTY ? vec2(0.0) : voxels[other_index];
                bool crossing = all(bvec3(here.y >= pc.min_weight, there.y >= pc.min_weight, (here.x < 0.0) != (there.x < 0.0)));
                uint id = HEADON_TSDF_EMPTY;
                if (crossing) {
                    surface[block] = 1u;
                    id = atomicAdd(counters.vertices, 1u);
                    if (id >= pc.max_vertices) {
                        atomicOr(counters.overflow, 1u);
                        id = HEADON_TSDF_EMPTY;
                    } else {
                        float s = here.x / (here.x - there.x);
                        vec3 p = vec3(voxel) + 0.5;
                        p[axis] += s;
                        positions[id] = vec4(p * pc.voxel_size, 1.0);
                        vertex_keys[id] = ivec4(voxel, axis);
                        if (WITH_COLOR) {
                            vec4 a = unpackUnorm4x8(colours[i]);
                            vec4 b = unpackUnorm4x8(colours[other_index]);
                            vertex_colours[id] = packUnorm4x8(mix(a, b, s));
                        }
                    }
                }
                edge_vertex[i * 3u + uint(axis)] = id;
            }
        }
    }
}
