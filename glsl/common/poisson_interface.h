// Push constants of the Poisson blend (compute/poisson ↔ glsl/poisson/*). Shared by C++ and GLSL.
//
// Buffers of a solve (compute/poisson/poisson_passes.h states the system):
//   frame buffers   destination and source as RGBA8 words, the mask as one float per pixel, the
//                   warm start as one vec4 per pixel, all frame_width × frame_height, row-major;
//   window buffers  one vec4 per pixel of a level's window, row-major: the iterate u (xyz, 0…255
//                   levels), the system (xyz = right-hand side, w = diagonal, 0 = fixed pixel) and
//                   the couplings to the left, right, upper and lower neighbour (x, y, z, w).
#ifndef HEADON_POISSON_INTERFACE_H
#define HEADON_POISSON_INTERFACE_H
#include "common/shared_types.h"

HEADON_SHADER_NAMESPACE_BEGIN

// Which guidance field: per neighbour pair and channel the stronger of the source's and the
// destination's difference (Pérez et al. 2003, eq. 13), or the source's alone (eq. 11), or by the
// mask: the source's between two pixels whose mask is ≥ 1 (copied), mixed at every other pair
// (a transition band of mask values in (0, 1), and the region's edge).
#define HEADON_POISSON_GUIDANCE_MIXED 0u
#define HEADON_POISSON_GUIDANCE_SOURCE 1u
#define HEADON_POISSON_GUIDANCE_BY_MASK 2u

// poisson/setup_cold, poisson/setup_warm, poisson/keep, poisson/paste: the level-0 window in the frame.
struct PoissonFramePush {
    uint frame_width;
    uint frame_height;
    uint window_x;
    uint window_y;
    uint window_width;
    uint window_height;
    uint guidance;       // HEADON_POISSON_GUIDANCE_*
    float warm_serial;   // setup_warm: the serial a warm-start pixel must carry; keep: the one it writes
};
HEADON_CHECK_SIZE(PoissonFramePush, 32);

// poisson/sweep, poisson/shared_sweeps, poisson/restrict, poisson/prolong: a level's window (and
// the coarser one).
struct PoissonLevelPush {
    uint width;
    uint height;
    uint coarse_width;   // restrict, prolong
    uint coarse_height;
    float omega;         // sweep, shared_sweeps: the Jacobi damping
    uint sweeps;         // shared_sweeps: how many sweeps the one workgroup runs
    uint pad0, pad1;
};
HEADON_CHECK_SIZE(PoissonLevelPush, 32);

// poisson/shared_sweeps sweeps a level of at most this many pixels in one workgroup.
#define HEADON_POISSON_SHARED_PIXELS 64u

HEADON_SHADER_NAMESPACE_END

#endif
