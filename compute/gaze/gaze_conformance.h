#pragma once
// Conformance of the pupil search (pupil_pass.h) against gaze_reference.h, on seeded procedural
// eye images (160 × 120: skin, two lid polygons of random size, tilt and opening, white sclera, a
// dark iris of random position that the lids may partly cover, ±8 levels of noise), three scenes:
//   gaze.pupil_score   max |Δ score| (luma, 0..1) over every candidate of both eyes; a candidate
//                      valid on one side only counts as error 1. Tolerance 1e-5: float sums of
//                      ≤ 300 weighted lumas in [0, 1] carry ~1e-6 relative error.
//   gaze.pupil_select  max |Δ position| (px) of the chosen, refined pupil, where the reference's
//                      best candidate beats the next by more than 1e-4 (else float may pick the
//                      neighbour legitimately). Tolerance 2e-3 px: a 1e-5 score error moves the
//                      parabola's vertex by ≤ 2e-3 steps at the curvatures of these discs.
#include <vector>

#include "compute/common/conformance.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"

namespace headon::gaze {

std::vector<conformance::Check> check_gaze_kernels(gpu::Context& context, graph::TransientPool& pool, uint32_t seed = 1);

}  // namespace headon::gaze
