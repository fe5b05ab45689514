#pragma once
// Conformance of marching cubes (glsl/mesh/) against mc_reference.h on the GPU's own volume (one
// frame fused): the same welded vertices on the same grid edges at the same places, and the same
// triangles with the same winding.
#include <vector>

#include "compute/common/conformance.h"
#include "compute/icp/icp_conformance.h"

namespace headon::mesh {

std::vector<conformance::Check> check_mesh_kernels(gpu::Context& context, graph::TransientPool& pool,
                                                   const depth::ConformanceFrame& frame);

}  // namespace headon::mesh
