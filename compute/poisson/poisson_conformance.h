#pragma once
// Conformance of the Poisson blend (poisson_passes.h: poisson.setup, .sweep, .restrict, .prolong,
// .words, .keep) against poisson_reference.h, on the seeded scenes of poisson_scene.h, each run
// by PoissonBlender with the default parameters:
//   poisson.schedule.<scene>  the GPU's float solution against the double reference running the
//                             same schedule from the same start: max |Δ| in levels. Tolerance 2^-10
//                             levels (64 float ulps of 255, the largest value): the schedule is a
//                             chain of contractions (sweeps) and corrections, each pass rounding to
//                             an ulp of the values (2^-16 at 255); measured ≤ 3.7e-4. Tight on
//                             purpose: a start off by one level (a warm-start tag matching a fresh
//                             buffer) came out of 7 V-cycles as 1.4e-3 and passed 2^-8.
//   poisson.solve.<scene>     the GPU's solution against the exact discrete solution: max |Δ| in
//                             levels. Tolerance 0.5 levels: the output is 8-bit, so within half a
//                             level the rounded blend differs from the exact one's by at most 1.
//   poisson.residual.mouth.mixed  max |b − A u| (levels) of the GPU's solution, the convergence
//                             the default schedule is set to reach (docs/performance.md): 0.01.
// Scenes: mouth.mixed (640×480, a 60×40 mouth, mixed gradients, cold start), eye.source (the
// 36×20 eye of the same frame, source gradients), warm.mouth (the next frame: the mouth's content
// moved by (2, 1) px, warm-started from the previous call's correction; the schedule's reference
// starts from the GPU's previous correction), band.by_mask (the mouth with a copied core and a
// mixed band, mask 0.5, over its outer 30 %), edge.source (37×23, a region cut by the left and
// bottom edges of the frame: the Neumann edge).
#include <cstdint>
#include <vector>

#include "compute/common/conformance.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"

namespace headon::poisson {

std::vector<conformance::Check> check_poisson_kernels(gpu::Context& context, graph::TransientPool& pool,
                                                      uint32_t seed = 1);

}  // namespace headon::poisson
