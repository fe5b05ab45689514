#version 460
// tsdf.allocate: every valid depth pixel inserts the blocks its truncation band crosses — the ray
// segment between depths d − μ and d + μ, walked block by block (Amanatides–Woo) — into the hash
// table, and appends each block it touches to this frame's touched list once (the block's stamp
// says whether this frame has already listed it). CPU reference: tsdf_reference.cpp (allocate).
//
// Insertion is lock-free: the invocation whose compare-and-swap claims an empty slot takes the next
// block index and publishes it in values[]; an invocation that finds the key but no index yet leaves
// the listing to the claimer. Atomics on a hash table are cheap on lavapipe (no barriers); the cost
// is one gathered probe per block, a few blocks per pixel.
#include "common/camera.glsl"
#include "common/tsdf_interface.h"

layout(local_size_x = 64) in;
layout(std430, binding = 0) coherent buffer Counters { TsdfCounters counters; };
layout(std430, binding = 1) coherent buffer Keys { uint keys[]; };
layout(std430, binding = 2) coherent buffer Values { uint values[]; };
layout(std430, binding = 3) writeonly buffer Blocks { ivec4 blocks[]; };
layout(std430, binding = 4) coherent buffer Stamps { uint stamps[]; };
layout(std430, binding = 5) writeonly buffer Touched { uint touched[]; };
layout(std430, binding = 6) readonly buffer Depth { float depth[]; };
layout(std430, binding = 7) readonly buffer Pose { mat4 reference_from_frame; };
layout(push_constant) uniform PushBlock { TsdfPush pc; };

#define HEADON_TSDF_NO_LOOKUP
#include "tsdf/hash.glsl"

void touch(uint index) {
    // A plain read first: most pixels reach blocks another pixel has already listed this frame, and
    // on lavapipe an atomic costs a per-lane loop where a load is one gather.
    if (stamps[index] == pc.frame) return;
    if (atomicExchange(stamps[index], pc.frame) != pc.frame) {
        uint t = atomicAdd(counters.touched, 1u);
        if (t < pc.max_blocks) touched[t] = index;
    }
}

void insert(ivec3 b) {
    if (!key_in_range(b)) {
        atomicOr(counters.overflow, HEADON_TSDF_OVERFLOW_RANGE);
        return;
    }
    uint key = pack_key(b);
    uint slot = slot_hash(b) & pc.slot_mask;
    for (uint i = 0u; i < HEADON_TSDF_MAX_PROBES; ++i) {
        // Plain read first (see touch): an occupied slot needs no compare-and-swap. A key read as
        // empty may be claimed meanwhile; the compare-and-swap below settles that.
        uint seen = keys[slot];
        if (seen == key) {
            uint index = values[slot];
            if (index != HEADON_TSDF_EMPTY) touch(index);
            return;
        }
        if (seen != HEADON_TSDF_EMPTY) {
            slot = (slot + 1u) & pc.slot_mask;
            continue;
        }
        uint previous = atomicCompSwap(keys[slot], HEADON_TSDF_EMPTY, key);
        if (previous == HEADON_TSDF_EMPTY) {
            uint index = atomicAdd(counters.blocks, 1u);
            if (index >= pc.max_blocks) {
                atomicOr(counters.overflow, HEADON_TSDF_OVERFLOW_BLOCKS);
                return;
            }
            blocks[index] = ivec4(b, 0);
            atomicExchange(values[slot], index);
            touch(index);
            return;
        }
        if (previous == key) {
            uint index = atomicOr(values[slot], 0u);
            if (index != HEADON_TSDF_EMPTY) touch(index);
            return;
        }
        slot = (slot + 1u) & pc.slot_mask;
    }
    atomicOr(counters.overflow, HEADON_TSDF_OVERFLOW_PROBES);
}

void allocate_pixel(uint i, mat4 world_from_frame) {
    float d = depth[i];
    if (!(d > 0.0 && d >= pc.depth_min && d <= pc.depth_max)) return;
    vec2 pixel = vec2(i % pc.width, i / pc.width);
    float block_size = pc.voxel_size * float(HEADON_TSDF_BLOCK);
    float z0 = max(d - pc.truncation, 1e-3);
    vec3 a = (world_from_frame * vec4(back_project(pixel, z0, pc.intrinsics), 1.0)).xyz / block_size;
    vec3 b = (world_from_frame * vec4(back_project(pixel, d + pc.truncation, pc.intrinsics), 1.0)).xyz / block_size;

    // Amanatides–Woo over unit cells from a to b.
    ivec3 cell = ivec3(floor(a));
    ivec3 last = ivec3(floor(b));
    vec3 dir = b - a;
    ivec3 step_dir = ivec3(sign(dir));
    vec3 inv = 1.0 / max(abs(dir), vec3(1e-30));
    vec3 boundary = vec3(cell) + vec3(greaterThan(dir, vec3(0.0)));
    vec3 t_max = mix(abs(boundary - a) * inv, vec3(1e30), equal(step_dir, ivec3(0)));
    vec3 t_delta = mix(inv, vec3(1e30), equal(step_dir, ivec3(0)));
    for (int n = 0; n < 32; ++n) {
        insert(cell);
        if (all(equal(cell, last))) break;
        if (t_max.x <= t_max.y && t_max.x <= t_max.z) {
            if (t_max.x > 1.0) break;
            cell.x += step_dir.x;
            t_max.x += t_delta.x;
        } else if (t_max.y <= t_max.z) {
            if (t_max.y > 1.0) break;
            cell.y += step_dir.y;
            t_max.y += t_delta.y;
        } else {
            if (t_max.z > 1.0) break;
            cell.z += step_dir.z;
            t_max.z += t_delta.z;
        }
    }
}

// A fixed number of invocations sweeps the pixels with a stride (as tsdf.integrate does): on
// lavapipe one workgroup per 64 pixels costs more in dispatch than the mostly empty pixels do.
void main() {
    mat4 world_from_frame = pc.pose * reference_from_frame;
    uint pixels = pc.width * pc.height;
    for (uint i = gl_GlobalInvocationID.x; i < pixels; i += pc.invocations) allocate_pixel(i, world_from_frame);
}
