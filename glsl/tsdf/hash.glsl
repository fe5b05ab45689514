// The block hash of common/tsdf_interface.h: key packing, slot hashing and the read-only lookup.
// The including shader declares `keys` and `values` (uint arrays) before including this file.
// CPU reference: compute/tsdf/tsdf_reference.cpp (pack_key, slot_hash).
#ifndef HEADON_TSDF_HASH_GLSL
#define HEADON_TSDF_HASH_GLSL
#include "common/tsdf_interface.h"

bool key_in_range(ivec3 b) {
    return all(bvec2(all(greaterThanEqual(b, ivec3(-HEADON_TSDF_KEY_BIAS))),
                     all(lessThan(b, ivec3(HEADON_TSDF_KEY_BIAS)))));
}

uint pack_key(ivec3 b) {
    uvec3 u = uvec3(b + HEADON_TSDF_KEY_BIAS);
    return u.x | (u.y << 10) | (u.z << 20);
}

uint slot_hash(ivec3 b) {
    uvec3 u = uvec3(b);
    return (u.x * 73856093u) ^ (u.y * 19349669u) ^ (u.z * 83492791u);
}

// Floor division of voxel coordinates into blocks (arithmetic shift rounds toward −∞).
ivec3 block_of(ivec3 voxel) { return voxel >> 3; }
uint local_index(ivec3 voxel) {
    ivec3 l = voxel & 7;
    return uint(l.x + 8 * l.y + 64 * l.z);
}

#ifndef HEADON_TSDF_NO_LOOKUP
// The block index stored for b, or HEADON_TSDF_EMPTY.
uint lookup_block(ivec3 b, uint slot_mask) {
    if (!key_in_range(b)) return HEADON_TSDF_EMPTY;
    uint key = pack_key(b);
    uint slot = slot_hash(b) & slot_mask;
    uint found = HEADON_TSDF_EMPTY;
    for (uint i = 0u; i < HEADON_TSDF_MAX_PROBES; ++i) {
        uint k = keys[slot];
        if (k == key) {
            found = values[slot];
            break;
        }
        if (k == HEADON_TSDF_EMPTY) break;
        slot = (slot + 1u) & slot_mask;
    }
    return found;
}
#endif

#endif
