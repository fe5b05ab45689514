#pragma once
// Conformance of the TSDF kernels against tsdf_reference.h on one frame pair: allocation (the GPU's
// touched blocks between the reference's subset and superset), integration of two frames at two
// poses (tsdf, weights, colour), and ray casting of the GPU's own volume (depth, normals, hits).
#include <vector>

#include "compute/common/conformance.h"
#include "compute/icp/icp_conformance.h"
#include "compute/tsdf/tsdf_params.h"

namespace headon::tsdf {

// Voxels of 1 cm by default: the room and kitchen frames span metres, and the reference integrates
// every touched voxel in double.
std::vector<conformance::Check> check_tsdf_kernels(gpu::Context& context, graph::TransientPool& pool,
                                                   const icp::ConformancePair& pair,
                                                   const TsdfParams& params = {.voxel_size_m = 0.01f, .color = true});

}  // namespace headon::tsdf
