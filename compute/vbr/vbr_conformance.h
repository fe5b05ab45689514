#pragma once
// Conformance of the video-based rendering passes (vbr_passes.h) against vbr_reference.h, on the
// seeded rig tube of compute/body (body::make_rig_scene: deformed by body.morph + body.skin and
// rastered at 160 × 120), its skin weights standing in for the part masks:
//   vbr.cross_project  max |Δ(dx, dy)| (px) over covered pixels, with each part's keyframe a random
//                      rigid motion of the rest (≤ 0.25 rad, ≤ 5 cm): tolerance 2e-4 px (float
//                      through a 4×4 pose on ~1 m coordinates, times fx = 150, is ~1e-5 px;
//                      masks within 1e-5)
//   vbr.composite      max |Δ| in 8-bit levels: random fields (±30 px, masks in [−0.2, 1]) over
//                      random keyframes with random alpha, against the unrounded reference;
//                      tolerance 0.6 levels (the GPU rounds once to 8 bits: 0.5, plus float error)
//   vbr.baseline       the same, random vertex colours: tolerance 0.6 levels
#include <vector>

#include "compute/common/conformance.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"

namespace headon::vbr {

std::vector<conformance::Check> check_vbr_kernels(gpu::Context& context, graph::TransientPool& pool, uint32_t seed = 1);

}  // namespace headon::vbr
