#pragma once
// Conformance of the face-fit kernels (facefit_passes.h) against facefit_reference.h. The scene: the
// model at a seeded random identity and expression, posed, is the "proxy" (its head's vertices and
// normals); the fit starts from the mean face 2° and 5 mm away. One iteration runs on the GPU and each
// pass is compared with the reference fed the GPU's own inputs, so every check isolates one kernel:
//   facefit.closest_points   the chosen proxy point against brute force: max |Δ distance| (m); a
//                            pruned/kept disagreement counts as infinite
//   facefit.jacobian         rows [J | r] against the double rows: max |Δ| relative to the row's max
//   facefit.normal_equations JᵀJ, Jᵀr, rᵀr against the double sum: max |ΔG_ij| / √(G_ii G_jj)
//   facefit.solve            the LM step: the new candidate pose and coefficients against the double
//                            Cholesky step; max |Δx| relative to max |x| (pose and coefficients)
#include <cstdint>
#include <string>
#include <vector>

#include "compute/common/conformance.h"
#include "compute/face/face_model.h"
#include "compute/facefit/facefit_passes.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"

namespace headon::facefit {

// The checks' scene: `problem` fits the model to itself at the seed's coefficients `truth` posed by
// `true_pose`, with exact landmarks (17–67); the fit starts at `start_pose` with the mean face.
struct FitScene {
    FitProblem problem;
    FitStage stage;
    glm::dmat4 true_pose{1.0}, start_pose{1.0};
    std::vector<double> truth;
    std::string error;  // set when the scene could not be built
};
FitScene make_fit_scene(const face::FaceModel& model, uint32_t seed);

// With the tracker's layout (facefit::tracker_fit_layout) the checks are named facefit.*.track and
// the identity is frozen at the scene's truth, as the tracker runs them.
std::vector<conformance::Check> check_facefit_kernels(gpu::Context& context, graph::TransientPool& pool,
                                                      const face::FaceModel& model, uint32_t seed = 1,
                                                      const FitLayout& layout = {});

// GPU milliseconds per pass of the last check_facefit_kernels run (for tests and benchmarks).
struct FaceFitKernelTimes {
    double closest_points = 0, jacobian = 0, normal_equations = 0, solve = 0;
};
FaceFitKernelTimes last_facefit_kernel_times();

}  // namespace headon::facefit
