#pragma once
// Poisson image editing (Pérez et al. 2003) as frame-graph passes, for the reenactment's mouth and
// eye insertion (paper §6.2): a source image, already warped into the destination's pixels, is
// blended into the destination inside a region, by the guidance of its gradients (or the stronger
// of its and the destination's: mixed gradients), the destination fixed around the region.
//
// The discrete system (poisson_reference.h solves exactly this in double). Values are 8-bit levels
// (0…255 as floats), per channel. In the window W (poisson_window.h), pixel p is *unknown* when
// mask(p) > 0 and all of p's 4-neighbours that exist in the frame lie in W; every other pixel is
// *fixed* at the destination f*. For an unknown p with the set N_p of its in-frame neighbours:
//     |N_p|·f_p − Σ_{q ∈ N_p} f_q = Σ_{q ∈ N_p} v_pq,
// with f_q = f*_q at fixed q, and the guidance, in whole levels, with g the source:
//     source:  v_pq = g_p − g_q
//     mixed:   v_pq = f*_p − f*_q  if |f*_p − f*_q| > |g_p − g_q|,  else g_p − g_q;
//     by mask: source where mask(p) ≥ 1 and mask(q) ≥ 1 (copied), mixed at every other pair.
// Neighbours missing at the frame's edge drop out (a Neumann boundary there), so a region that
// touches the edge is still well posed as long as some fixed pixel borders it.
//
// The solve (passes, `name` = "poisson" by default), a geometric multigrid of damped Jacobi sweeps:
//   name.setup                 the system (xyz = Σ v, w = |N_p|, 0 = fixed), the couplings (1 per
//                              existing neighbour) and the start: the source at unknown pixels (+ the
//                              warm start's correction, below), the destination at fixed ones;
//   per V-cycle c, at level l (window halved per level, poisson_levels()):
//   name.sweep.l<l>.c<c>.<i>   damped Jacobi, u ← (1−ω)u + ω(Σ_q c_q·u_q + b)/d (sweep.comp);
//   name.shared_sweeps.l<l>.c<c>.<pre|post|coarsest>  instead, on a level of at most 64 pixels,
//                              that run of sweeps in one workgroup (shared_sweeps.comp);
//   name.restrict.l<l>.c<c>    level l+1's problem for the correction: a coarse cell is unknown when
//                              all its 2×2 children are; right-hand side = the children's residuals
//                              summed, operator ½·PᵀAP (P piecewise constant), correction 0;
//   name.prolong.l<l>.c<c>     the coarse correction, bilinear, added at unknown pixels;
//   name.words                 the level-0 iterate rounded to RGBA8 words of the window;
//   name.keep                  (warm start given) u − source into the warm-start buffer.
// Pre- and post-sweeps per level, coarsest sweeps and cycles come from PoissonParams. So the whole
// solve is one submission with no CPU round trip; coarse levels only shrink the smooth error, and
// the fixed point of level 0's sweeps is the system's solution whatever the schedule. How close a
// schedule gets is measured, not guaranteed: conformance poisson.residual / poisson.solve, and
// docs/performance.md for cycles against residual.
//
// Warm start: a vec4 per frame pixel, xyz = the previous solution minus the previous source, w =
// the serial (≥ 0) of the frame that wrote it. setup uses a pixel's xyz when its w equals
// `warm_serial_read`; keep writes every window pixel with `warm_serial_write` (solved) or
// kUnsolved (fixed). A caller with no previous frame reads kNoSerial, which nothing carries (a fresh
// buffer must be filled with kUnsolved, whose xyz are then not 0).
// Warm-starting the correction rather than the colour: when the mouth moves, the content moves
// with the source, while the correction that fits it to the destination changes slowly.
#include <cstdint>
#include <string>

#include "compute/poisson/poisson_params.h"
#include "compute/poisson/poisson_window.h"
#include "engine/graph/frame_graph.h"

namespace headon::poisson {

constexpr float kUnsolved = -1.0f;  // w of a pixel no frame solved (keep, a cleared buffer)
constexpr float kNoSerial = -2.0f;  // a warm_serial_read that matches no pixel: a cold start

struct PoissonInputs {
    uint32_t frame_width = 0, frame_height = 0;
    graph::BufferHandle destination;  // RGBA8 words (engine/util/pixel_packing.h), frame-sized
    graph::BufferHandle source;       // RGBA8 words, frame-sized, in the destination's pixels
    graph::BufferHandle mask;         // float per frame pixel, > 0 = in the region; Guidance::by_mask
                                      // also reads ≥ 1 = copied, (0, 1) = mixed band
    PoissonWindow window;             // check_window() holds; the region's pixels lie in it
    graph::BufferHandle warm;         // optional: frame-sized vec4 warm start (read, then written)
    float warm_serial_read = kNoSerial; // setup: the serial whose corrections to use
    float warm_serial_write = 0.0f;   // keep: the serial to write (exact in float: < 2^24)
};

struct PoissonSolve {
    graph::BufferHandle solution;  // vec4 per window pixel, xyz in levels (fixed pixels = destination)
    graph::BufferHandle system;    // vec4 per window pixel: xyz = Σ v, w = |N_p| (0 = fixed)
    graph::BufferHandle couplings; // vec4 per window pixel: 1 per existing left/right/up/down neighbour
    graph::BufferHandle words;     // RGBA8 word per window pixel: the solution rounded, alpha 255
    graph::BufferHandle warm;      // the next version of inputs.warm (invalid without one)
};

// The vec4 count of a frame-sized warm-start buffer.
inline size_t warm_start_values(uint32_t frame_width, uint32_t frame_height) {
    return size_t(frame_width) * size_t(frame_height);
}

// Adds the passes above. Preconditions: check_window(frame, window) holds, buffers are frame-sized.
PoissonSolve add_poisson_solve(graph::FrameGraph& graph, const PoissonInputs& inputs, const PoissonParams& params,
                               const std::string& name = "poisson");

// `name`.paste: the solve's unknown pixels written into `frame_words` (RGBA8, frame-sized; e.g.
// inputs.destination itself) in place; returns its next version. Work: the window only.
graph::BufferHandle add_poisson_paste(graph::FrameGraph& graph, graph::BufferHandle frame_words,
                                      const PoissonSolve& solve, const PoissonInputs& inputs,
                                      const std::string& name = "poisson");

// Passes and level-0-equivalent sweeps of a schedule (for benches and docs): a sweep at level l
// costs 4^-l of a level-0 sweep.
struct ScheduleCost {
    uint32_t passes = 0;
    uint32_t level0_sweeps = 0;
    double equivalent_sweeps = 0;
};
ScheduleCost schedule_cost(glm::uvec2 window, const PoissonParams& params);

}  // namespace headon::poisson
