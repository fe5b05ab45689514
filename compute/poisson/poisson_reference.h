#pragma once
// CPU reference of the Poisson blend, in double: the system stated in poisson_passes.h built the
// same way, its exact solution (conjugate gradients to a residual of 1e-10 levels: the matrix is
// symmetric positive definite whenever some fixed pixel borders the region), the residual of any
// iterate, and the GPU's schedule (Jacobi sweeps, restriction, prolongation, V-cycles) step by step,
// so the passes can be checked both against the schedule they run and against the answer.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "compute/poisson/poisson_params.h"
#include "compute/poisson/poisson_window.h"
#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::poisson::reference {

// One level of the solve: per window pixel the iterate u (levels), the system (xyz = right-hand
// side, w = diagonal, 0 = fixed) and the couplings to the left, right, upper and lower neighbour
// (x, y, z, w; the row's off-diagonals negated), as the GPU's buffers hold them.
struct Level {
    uint32_t width = 0, height = 0;
    std::vector<glm::dvec3> u;
    std::vector<glm::dvec4> system;
    std::vector<glm::dvec4> couplings;
    size_t index(uint32_t x, uint32_t y) const { return size_t(y) * width + x; }
};

struct System {
    uint32_t frame_width = 0, frame_height = 0;
    PoissonWindow window;
    Level level0;                        // u = the cold start (source inside, destination outside)
    std::vector<glm::dvec3> source;      // window pixels, levels (for warm starts)
    std::vector<glm::dvec3> destination; // window pixels, levels (the fixed values)
    size_t unknowns = 0;
};

// The system of poisson_passes.h. Errors: images of different or zero size, a window outside.
Result<System> build_system(const Image<glm::u8vec3>& destination, const Image<glm::u8vec3>& source,
                            const Image<float>& mask, const PoissonWindow& window, Guidance guidance);

// The exact solution on the window (fixed pixels = destination). Errors: no convergence (a region
// with no fixed pixel next to it).
Result<std::vector<glm::dvec3>> solve_exact(const System& system);

// max over unknown pixels and channels of |b − (n·u_p − Σ_q u_q)| (level 0: every coupling 1 or 0), fixed pixels read as the
// destination whatever `u` holds there.
double max_residual(const System& system, const std::vector<glm::dvec3>& u);

// The schedule's steps, as the shaders compute them.
Level jacobi_sweep(const Level& level, double omega);
Level restrict_residual(const Level& fine, glm::uvec2 coarse_size);  // u = 0
std::vector<glm::dvec3> prolong_correction(const Level& fine, const Level& coarse);         // the new fine u
// The whole schedule from `start` (window-sized: the cold start, or a warm one).
std::vector<glm::dvec3> run_schedule(const System& system, const std::vector<glm::dvec3>& start,
                                     const PoissonParams& params);

// The start the GPU's setup makes from a warm-start correction (window-sized, applied where
// `valid`): source + correction at unknown pixels, destination at fixed ones.
std::vector<glm::dvec3> warm_start(const System& system, const std::vector<glm::dvec3>& correction,
                                   const std::vector<bool>& valid);

}  // namespace headon::poisson::reference
