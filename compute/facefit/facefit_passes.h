#pragma once
// The face-model fit on the GPU as frame-graph passes (issue 9 item 3): Levenberg–Marquardt over the
// rigid pose and every morph-target coefficient of the face model, against a static proxy mesh
// (dense point-to-point and point-to-plane terms on closest-point correspondences) and lifted 3-D
// landmarks, with the statistical regulariser. Every iteration is five passes, none waiting for the CPU:
//
//   face.blendshapes, face.*_normals          the model at the candidate coefficients (compute/face)
//   facefit.closest_points.s<S>.i<I>          correspondences, pruned by distance and normal angle
//   facefit.jacobian.s<S>.i<I>                three weighted rows [J | r] per constraint
//   facefit.normal_equations.s<S>.i<I>        their Gram matrix (JᵀJ, Jᵀr, rᵀr), in chunks of rows
//   facefit.gram_sum.s<S>.i<I>                the chunks added up
//   facefit.solve.s<S>.i<I>                   accept or reject, damped Cholesky step, new candidate
//
// This is the reduce + solve shape of compute/icp's Gauss–Newton with 166 unknowns instead of 6; the
// CPU reference of one iteration is facefit_reference.h. Layouts: glsl/common/facefit_interface.h.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "common/facefit_interface.h"
#include "compute/face/blendshape_passes.h"
#include "compute/facefit/facefit_params.h"
#include "compute/facefit/fit_layout.h"
#include "compute/facefit/proxy_grid.h"

namespace headon::facefit {

// What the fit is fitted to, on the host. Dense constraints come first in constraint_vertices
// (model render vertices), then one vertex per landmark target.
struct FitProblem {
    ProxyGrid grid;
    std::vector<glm::vec4> proxy_points;   // xyz, proxy space
    std::vector<glm::vec4> proxy_normals;  // unit xyz
    std::vector<uint32_t> constraint_vertices;
    uint32_t dense_count = 0;
    std::vector<glm::vec3> landmark_targets;  // proxy space, one per landmark constraint
    std::vector<float> landmark_weights;      // relative (0: unused), scaled by each stage's weight

    uint32_t landmark_count() const { return uint32_t(landmark_targets.size()); }
    uint32_t constraint_count() const { return dense_count + landmark_count(); }
};

struct FitProblemBuffers {
    graph::BufferHandle constraint_vertices, grid, cell_start, cell_vertices, proxy_points, proxy_normals;
    uint32_t dense_count = 0, landmark_count = 0;
};
FitProblemBuffers upload_fit_problem(graph::FrameGraph& graph, const FitProblem& problem);

// The landmark constraints of one stage (FitConstraint per landmark, point-to-point only).
std::vector<shader::FitConstraint> landmark_constraints(const FitProblem& problem, float landmark_weight_per_mm2);

// The push constants a stage gives the closest-point and solve passes.
shader::ClosestPointPush closest_point_push(const FitProblem& problem, const FitStage& stage);
shader::FitSolvePush solve_push(const face::FaceModel& model, const FaceFitParams& params, const FitStage& stage,
                                bool first_iteration);

// Weights per mm² in the parameters, per m² in the kernels (residuals are in metres).
constexpr float k_per_mm2 = 1e6f;

// A dense constraint's weight in the kernels' units for a weight per mm² in the parameters, normalised
// by their number so that the dense term weighs the same whatever the model's resolution (1000 per
// mm² of RMS residual). Shared by the face fit and the tracker.
inline float dense_constraint_weight(float per_mm2, uint32_t dense_count) {
    return dense_count ? per_mm2 * k_per_mm2 * (1000.0f / float(dense_count)) : 0.0f;
}

// The single passes (suffix e.g. ".s0.i3").
graph::BufferHandle add_closest_points(graph::FrameGraph& graph, const FitProblemBuffers& problem,
                                       graph::BufferHandle state, const face::FaceMesh& mesh,
                                       graph::BufferHandle landmarks, const shader::ClosestPointPush& push,
                                       const std::string& suffix);
graph::BufferHandle add_jacobian_rows(graph::FrameGraph& graph, const face::FaceModelBuffers& model,
                                      const FitProblemBuffers& problem, graph::BufferHandle state,
                                      graph::BufferHandle positions, graph::BufferHandle constraints,
                                      const std::string& suffix, const FitLayout& layout = {});
// The full layout.columns()² Gram matrix (row-major): two passes, normal_equations and gram_sum.
graph::BufferHandle add_normal_equations(graph::FrameGraph& graph, graph::BufferHandle rows, uint32_t row_count,
                                         const std::string& suffix, const FitLayout& layout = {});

// The solve's read-write buffers; add_lm_solve advances every handle to its next version.
struct SolveBuffers {
    graph::BufferHandle state;          // FaceFitState
    graph::BufferHandle coefficients;   // the candidate's, HEADON_FACE_MAX_TARGETS floats
    graph::BufferHandle accepted_gram;  // layout.columns()² floats
    graph::BufferHandle scratch;        // (layout.unknowns() + 1) · layout.unknowns() floats
};
SolveBuffers create_solve_buffers(graph::FrameGraph& graph, const shader::FaceFitState& initial_state,
                                  const std::vector<float>& initial_coefficients, const FitLayout& layout = {});
// push.first_target must be layout.first_target().
void add_lm_solve(graph::FrameGraph& graph, SolveBuffers& buffers, graph::BufferHandle gram,
                  const shader::FitSolvePush& push, const std::string& suffix, const FitLayout& layout = {});

// Every stage and iteration of `params`, from the parameters in `buffers` (the candidate = the
// start). On return buffers.state holds the best evaluated parameters (accepted_pose, accepted[]).
void add_face_fit(graph::FrameGraph& graph, const face::FaceModel& model, const face::FaceModelBuffers& model_buffers,
                  const FitProblem& problem, const FitProblemBuffers& problem_buffers, SolveBuffers& buffers,
                  const FaceFitParams& params);

}  // namespace headon::facefit
