#pragma once
// Parameters of the voxel-hashed TSDF, shared by the GPU passes and the CPU reference.
#include <cstdint>

namespace headon::tsdf {

struct TsdfParams {
    float voxel_size_m = 0.004f;  // paper §4.2: 4 mm
    // Truncation distance μ; 0 = 5 voxels. Samples more than μ behind the surface are not fused.
    float truncation_m = 0.0f;
    float max_weight = 64.0f;     // weight cap: the running average forgets slowly beyond this many frames
    uint32_t max_blocks = 32768;  // capacity (8³ voxels each, at most 32768); the table has ≥ 2× as many slots
    bool color = false;           // keep an RGB running average per voxel
    float depth_min_m = 0.1f;     // depth samples outside [min, max] are not fused
    float depth_max_m = 4.0f;

    float truncation() const { return truncation_m > 0.0f ? truncation_m : 5.0f * voxel_size_m; }
};

}  // namespace headon::tsdf
