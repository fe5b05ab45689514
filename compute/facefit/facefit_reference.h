#pragma once
// CPU reference of the face fit's GPU passes (glsl/facefit/*), in double: the closest-point search
// (brute force over every proxy vertex), the Jacobian rows, the normal equations and one
// Levenberg–Marquardt step. The same algorithm as the kernels; headon conformance compares them.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "common/facefit_interface.h"
#include "compute/face/face_model.h"
#include "compute/facefit/fit_layout.h"

namespace headon::facefit::reference {

// A point constraint (glsl/common/facefit_interface.h FitConstraint), in double.
struct Constraint {
    glm::dvec3 target{0.0};
    double point_weight = 0;
    glm::dvec3 normal{0.0};
    double plane_weight = 0;
};

struct ClosestPointRule {
    double max_distance_m = 0.01;
    double min_normal_cos = 0.7;
    double point_weight = 0, plane_weight = 0;  // in the kernel's units (per m²)
    double robust_scale_m = 0;                  // Cauchy weight 1 / (1 + (d / scale)²); 0: off
};

// Dense constraints for constraint_vertices[0 … dense_count), then `landmarks` copied. positions and
// normals are the model's render vertices in model space; the proxy is in proxy space.
std::vector<Constraint> closest_points(const glm::dmat4& pose, std::span<const glm::dvec3> positions,
                                       std::span<const glm::dvec3> normals,
                                       std::span<const uint32_t> constraint_vertices, uint32_t dense_count,
                                       std::span<const Constraint> landmarks, std::span<const glm::dvec3> proxy_points,
                                       std::span<const glm::dvec3> proxy_normals, const ClosestPointRule& rule);

// HEADON_FIT_ROWS_PER_CONSTRAINT rows of layout.columns() values per constraint.
std::vector<double> jacobian_rows(const face::FaceModel& model, const glm::dmat4& pose,
                                  std::span<const glm::dvec3> positions, std::span<const uint32_t> constraint_vertices,
                                  std::span<const Constraint> constraints, const FitLayout& layout = {});

// The columns² Gram matrix of rows of `columns` values (row-major).
std::vector<double> normal_equations(std::span<const double> rows, uint32_t columns = HEADON_FIT_COLUMNS);

// The solve pass's inputs and outputs (FaceFitState, the candidate's coefficients).
struct LmState {
    glm::dmat4 accepted_pose{1.0}, candidate_pose{1.0};
    double accepted_energy = 0, candidate_energy = 0, lambda = 0;
    uint32_t accepted_steps = 0, rejected_steps = 0, failed_solves = 0, iterations = 0;
    std::vector<double> accepted;                // HEADON_FACE_MAX_TARGETS
    std::vector<double> candidate_coefficients;  // HEADON_FACE_MAX_TARGETS
    std::vector<double> accepted_gram;           // layout.columns()²
};

struct LmRule {
    uint32_t identity_count = 0, expression_count = 0;
    double identity_weight = 0, expression_weight = 0;
    bool first_iteration = false;
    bool last_iteration = false;
    double lambda_initial = 1e-3;
    uint32_t frozen_targets = 0;  // targets below this keep their values (FitSolvePush::frozen_targets)
    FitLayout layout;             // the rows' columns: the solve's unknowns
};

// One step of glsl/facefit/solve.comp: accept or reject the evaluated candidate (whose Gram matrix
// is `gram`), then the damped step from the accepted parameters into a new candidate.
void lm_step(LmState& state, std::span<const double> gram, const LmRule& rule);

// Energy of the candidate: rᵀr from the Gram matrix plus the regulariser.
double candidate_energy(std::span<const double> gram, std::span<const double> coefficients, const LmRule& rule);

}  // namespace headon::facefit::reference
