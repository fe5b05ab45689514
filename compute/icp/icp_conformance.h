#pragma once
// Conformance of the ICP kernels against icp_reference.h on one frame pair: the reduction
// (correspondences + Jacobian rows + sums) for both methods, the 6×6 solve and pose update, and
// the whole coarse-to-fine alignment (and, where the pair's true motion is known, both
// alignments against it). The GPU gets the CPU reference's pyramids (as float), so
// the checks isolate the ICP kernels from depth preprocessing.
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "compute/common/conformance.h"
#include "compute/depth/depth_conformance.h"
#include "compute/icp/icp_params.h"

namespace headon::icp {

struct ConformancePair {
    std::string label;
    depth::ConformanceFrame source, target;
    glm::dmat4 initial{1.0};  // target_from_source guess
    // The true target_from_source where it is known (synthetic pairs): the alignment of both the
    // GPU and the CPU reference is then also checked against it, so that the two cannot agree on
    // a wrong answer (such as staying at the initial guess).
    std::optional<glm::dmat4> truth;
};

std::vector<conformance::Check> check_icp_kernels(gpu::Context& context, graph::TransientPool& pool,
                                                  const ConformancePair& pair, const depth::DepthParams& depth_params = {},
                                                  const IcpParams& icp_params = {});

}  // namespace headon::icp

namespace headon::icp {

// A view of one plane leaves three directions unconstrained: the CPU reference refuses the step
// (pivot below HEADON_ICP_PIVOT_FLOOR) and the GPU solve must too, leaving the pose unchanged.
conformance::Check check_icp_degenerate(gpu::Context& context, graph::TransientPool& pool);

}  // namespace headon::icp
