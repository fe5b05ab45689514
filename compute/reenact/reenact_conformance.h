#pragma once
// Conformance of the reenactment's own kernels against their CPU references, on seeded procedural
// input (needs no data):
//   reenact.mouth_warp   a noisy 200 × 150 source image, random inner-lip polygons (open mouths of
//                        random size, position and tilt) for the target and the source, a 240 × 180
//                        output: max |Δ channel| (8-bit levels) over the pixels both sides call
//                        inside the fan (and the Poisson mask: copied core, mixed band, outside). Tolerance 1 level: float and double bilinear weights differ
//                        by ~1e-6, which moves a value across a rounding boundary by at most one
//                        level. A pixel inside (or in the core) on one side only — exactly on a fan
//                        edge or on the core's border — may be at most 0.5 % of the region's; more,
//                        or a mask outside the fan, counts as an error of 255.
#include <vector>

#include "compute/common/conformance.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"

namespace headon::reenact {

std::vector<conformance::Check> check_reenact_kernels(gpu::Context& context, graph::TransientPool& pool, uint32_t seed = 1);

}  // namespace headon::reenact
