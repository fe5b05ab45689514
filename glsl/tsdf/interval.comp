#version 460
// tsdf.interval: the ray interval of every image tile (HEADON_TSDF_TILE² pixels): the depth range
// [min, max] of the blocks the last frame touched whose projection covers the tile — the ray-interval
// splatting of voxel hashing, so the ray caster marches only where there is surface. Each block's
// eight corners are projected; the tiles under their bounding rectangle take the corners' z range by
// atomicMin/atomicMax on the float bits (positive floats order like their bits). Blocks with a
// corner nearer than depth_min are skipped. CPU reference: tsdf_reference.cpp (tile_intervals).
#include "common/tsdf_interface.h"

layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Counters { TsdfCounters counters; };
layout(std430, binding = 1) readonly buffer Blocks { ivec4 blocks[]; };
layout(std430, binding = 2) readonly buffer Touched { uint touched[]; };
layout(std430, binding = 3) buffer Tiles { uvec2 tiles[]; };  // (min, max) float bits
layout(push_constant) uniform PushBlock { TsdfPush pc; };

void main() {
    uint count = min(counters.touched, pc.max_blocks);
    uvec2 tile_count = (uvec2(pc.width, pc.height) + uint(HEADON_TSDF_TILE - 1)) / uint(HEADON_TSDF_TILE);
    float block_size = pc.voxel_size * float(HEADON_TSDF_BLOCK);
    vec2 f = pc.intrinsics.xy, c = pc.intrinsics.zw;
    for (uint i = gl_GlobalInvocationID.x; i < count; i += pc.invocations) {
        vec3 origin = vec3(blocks[touched[i]].xyz) * block_size;
        vec2 lo = vec2(1e30), hi = vec2(-1e30);
        float z_lo = 1e30, z_hi = 0.0;
        for (int k = 0; k < 8; ++k) {
            vec3 corner = origin + vec3(k & 1, (k >> 1) & 1, k >> 2) * block_size;
            vec3 p = (pc.pose * vec4(corner, 1.0)).xyz;
            vec2 uv = f * p.xy / max(p.z, 1e-6) + c;
            lo = min(lo, uv);
            hi = max(hi, uv);
            z_lo = min(z_lo, p.z);
            z_hi = max(z_hi, p.z);
        }
        if (z_lo < pc.depth_min) continue;
        ivec2 t0 = max(ivec2(floor(lo / float(HEADON_TSDF_TILE))), ivec2(0));
        ivec2 t1 = min(ivec2(floor(hi / float(HEADON_TSDF_TILE))), ivec2(tile_count) - 1);
        for (int ty = t0.y; ty <= t1.y; ++ty)
            for (int tx = t0.x; tx <= t1.x; ++tx) {
                uint tile = uint(ty) * tile_count.x + uint(tx);
                atomicMin(tiles[tile].x, floatBitsToUint(z_lo));
                atomicMax(tiles[tile].y, floatBitsToUint(z_hi));
            }
    }
}
