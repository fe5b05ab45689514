#pragma once
// Conformance of the transfer kernels (transfer_passes.h) against transfer_reference.h. The scene:
// the model at a seeded random identity and expression, posed, is the fit; the "proxy" is the same
// model's face, head and neck at another identity, posed alike, so its vertices lie from 0 to ~1 cm
// off the fitted surface (some kept, some pruned). Each pass is compared with the reference fed the
// GPU's own inputs:
//   transfer.correspondences  status (found / kept / in region) must agree, else the error is
//                             infinite; then |Δ distance| and, on the same triangle, |Δ point| (m)
//   transfer.masks            the interpolated region masks (unitless, 0 … 1)
//   transfer.deltas           the rotated, interpolated displacements from the GPU's correspondences (m)
#include <cstdint>
#include <vector>

#include "compute/common/conformance.h"
#include "compute/face/face_model.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"

namespace headon::transfer {

std::vector<conformance::Check> check_transfer_kernels(gpu::Context& context, graph::TransientPool& pool,
                                                       const face::FaceModel& model, uint32_t seed = 1);

}  // namespace headon::transfer
