#pragma once
// Parameters of the Poisson blend (compute/poisson): which guidance field, how far around the
// region the solve reaches, and the multigrid schedule of Jacobi sweeps. poisson_passes.h states
// the system and the schedule exactly.
#include <cstdint>

#include "common/poisson_interface.h"

namespace headon::poisson {

enum class Guidance : uint32_t {
    mixed = HEADON_POISSON_GUIDANCE_MIXED,    // per pair and channel the stronger of source/destination
    source = HEADON_POISSON_GUIDANCE_SOURCE,  // the source's gradients only ("seamless cloning")
    // paper §6.2's two masks in one: copied (source gradients) where both pixels of a pair have
    // mask ≥ 1, mixed at every other pair (a band of mask values in (0, 1), the region's edge)
    by_mask = HEADON_POISSON_GUIDANCE_BY_MASK,
};

struct PoissonParams {
    Guidance guidance = Guidance::mixed;
    // Fixed destination pixels kept around the region's bounding box (at least 1: the boundary).
    uint32_t border = 2;
    // Levels of the multigrid: 0 = as many as halving allows (each coarser window at least 2 px on
    // its short side); 1 = no coarse level, plain damped Jacobi on the frame's pixels.
    uint32_t max_levels = 0;
    // V-cycles; each does pre_sweeps, the coarser levels, post_sweeps at every level but the
    // coarsest, which gets coarsest_sweeps (with max_levels = 1 a cycle is coarsest_sweeps sweeps).
    // The defaults bring the mouth-sized region of the conformance scene from a cold start to a
    // residual below 0.01 levels (measured in the double reference: 0.0063 after 7 cycles, 0.018
    // after 6; 2+2 sweeps need 11 cycles); a warm-started caller needs fewer (docs/performance.md,
    // "Poisson blend").
    uint32_t cycles = 7;
    uint32_t pre_sweeps = 4;
    uint32_t post_sweeps = 4;
    uint32_t coarsest_sweeps = 16;
    // Jacobi damping: 4/5 damps the highest frequencies of the 5-point Laplacian best (the smoother
    // a multigrid needs); undamped Jacobi leaves the checkerboard mode untouched.
    float omega = 0.8f;
};

}  // namespace headon::poisson
