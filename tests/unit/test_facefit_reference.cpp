// The face fit's CPU reference (compute/facefit/facefit_reference.h), which the GPU kernels are
// checked against: its Jacobian rows are the derivatives of its residuals (central differences),
// its normal equations are the rows' Gram matrix, and its LM step lowers the energy of a
// least-squares problem it was built from. Also the proxy grid's cell lists.
#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/face/blendshape_reference.h"
#include "compute/facefit/facefit_reference.h"
#include "compute/facefit/proxy_grid.h"
#include "face_model_fixture.h"

using namespace headon;
using namespace headon::facefit;

namespace {

glm::dmat3 rodrigues(const glm::dvec3& w) {
    const double theta = glm::length(w);
    if (theta < 1e-15) return glm::dmat3(1.0);
    return glm::dmat3(glm::rotate(glm::dmat4(1.0), theta, w / theta));
}

// The model at coefficients c, evaluated at `vertices` only (the rest left at 0): what the rows read.
std::vector<glm::dvec3> positions_at(const face::FaceModel& model, const std::vector<double>& c,
                                     const std::vector<uint32_t>& vertices) {
    std::vector<glm::dvec3> out(model.vertex_count(), glm::dvec3(0.0));
    for (uint32_t v : vertices) {
        glm::dvec3 p(model.neutral[v]);
        for (uint32_t t = 0; t < model.target_count(); ++t) p += c[t] * model.delta(t, v);
        out[v] = p;
    }
    return out;
}

// The residuals of the rows for parameters x = (ω, τ, coefficients), the constraints held fixed.
std::vector<double> residuals(const face::FaceModel& model, const glm::dmat4& pose, const std::vector<double>& x,
                              const std::vector<uint32_t>& vertices,
                              const std::vector<reference::Constraint>& constraints) {
    const glm::dmat3 R = rodrigues({x[0], x[1], x[2]}) * glm::dmat3(pose);
    glm::dmat4 moved(R);
    moved[3] = glm::dvec4(glm::dvec3(pose[3]) + glm::dvec3(x[3], x[4], x[5]), 1.0);
    const std::vector<double> c(x.begin() + 6, x.end());
    const std::vector<glm::dvec3> positions = positions_at(model, c, vertices);
    const std::vector<double> rows = reference::jacobian_rows(model, moved, positions, vertices, constraints);
    std::vector<double> r;
    for (size_t i = HEADON_FIT_RESIDUAL_COLUMN; i < rows.size(); i += HEADON_FIT_COLUMNS) r.push_back(rows[i]);
    return r;
}

}  // namespace

TEST(FaceFitReference, JacobianRowsAreTheResidualsDerivatives) {
    HEADON_REQUIRE_FACE_MODEL(f);
    const face::FaceModel& model = f->model;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    const glm::dmat4 pose = glm::translate(glm::dmat4(1.0), glm::dvec3(0.01, -0.03, 0.8)) *
                            glm::rotate(glm::dmat4(1.0), 0.3, glm::normalize(glm::dvec3(0.2, 1, 0.1)));
    std::vector<double> x(6 + model.target_count(), 0.0);
    for (uint32_t t = 0; t < model.target_count(); ++t) x[6 + t] = t < model.identity_count ? u(rng) : 0.5 + 0.3 * u(rng);
    // A few constraints with both weights, targets a few millimetres off their vertices.
    const std::vector<uint32_t> vertices = {10, 2000, 5000, model.landmarks.multi_pie_68[30]};
    // The full evaluation once, so the sparse one the differences use is checked against it.
    const std::vector<glm::dvec3> positions =
        face::reference::evaluate(model, std::vector<double>(x.begin() + 6, x.end()));
    const std::vector<glm::dvec3> sparse = positions_at(model, std::vector<double>(x.begin() + 6, x.end()), vertices);
    for (uint32_t v : vertices) EXPECT_LT(glm::length(positions[v] - sparse[v]), 1e-12);
    std::vector<reference::Constraint> constraints;
    for (uint32_t v : vertices) {
        const glm::dvec3 p(pose * glm::dvec4(positions[v], 1.0));
        constraints.push_back({p + 0.003 * glm::dvec3(u(rng), u(rng), u(rng)), 0.3e6,
                               glm::normalize(glm::dvec3(u(rng), u(rng), 1.0)), 1.2e6});
    }
    const std::vector<double> rows = reference::jacobian_rows(model, pose, positions, vertices, constraints);
    const double h = 1e-6;
    double worst = 0;
    for (uint32_t k = 0; k < 6 + model.target_count(); ++k) {
        std::vector<double> plus = x, minus = x;
        plus[k] += h;
        minus[k] -= h;
        const std::vector<double> rp = residuals(model, pose, plus, vertices, constraints);
        const std::vector<double> rm = residuals(model, pose, minus, vertices, constraints);
        const uint32_t column = k < 6 ? k : HEADON_FIT_FIRST_TARGET_COLUMN + (k - 6);
        for (size_t r = 0; r < rp.size(); ++r) {
            // Row r's residual depends on x through p only; ω is applied about the model origin.
            const double numeric = (rp[r] - rm[r]) / (2 * h);
            worst = std::max(worst, std::abs(numeric - rows[r * HEADON_FIT_COLUMNS + column]));
        }
    }
    // Residual rows are ~1e3 per metre; central differences at h = 1e-6 are exact to ~1e-5 here.
    EXPECT_LT(worst, 1e-4);
}

TEST(FaceFitReference, NormalEquationsAreTheGramMatrixAndTheStepLowersTheEnergy) {
    HEADON_REQUIRE_FACE_MODEL(f);
    const face::FaceModel& model = f->model;
    // A linear least-squares problem in the rows' own terms: random J, and residuals r = −J x* that
    // a step of x* cancels exactly.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    const uint32_t n = HEADON_FIT_COLUMNS;
    std::vector<double> solution(n, 0.0), rows(400 * n, 0.0);
    for (uint32_t c = 0; c < n; ++c)
        if (c < 6) solution[c] = 0.01 * u(rng);
        else if (c >= 8 && c - 8 < model.target_count()) solution[c] = c - 8 < model.identity_count ? u(rng) : 0.5 + 0.4 * u(rng);
    for (size_t r = 0; r < 400; ++r) {
        double residual = 0;
        for (uint32_t c = 0; c < n; ++c)
            if (c != 6 && c != 7 && (c < 8 || c - 8 < model.target_count())) {
                rows[r * n + c] = 10 * u(rng);
                residual -= rows[r * n + c] * solution[c];
            }
        rows[r * n + HEADON_FIT_RESIDUAL_COLUMN] = residual;
    }
    const std::vector<double> gram = reference::normal_equations(rows);
    EXPECT_NEAR(gram[5 * n + 9], [&] {
        double s = 0;
        for (size_t r = 0; r < 400; ++r) s += rows[r * n + 5] * rows[r * n + 9];
        return s;
    }(), 1e-9);
    reference::LmState state;
    state.accepted.assign(HEADON_FACE_MAX_TARGETS, 0.0);
    state.candidate_coefficients.assign(HEADON_FACE_MAX_TARGETS, 0.0);
    const reference::LmRule rule{.identity_count = model.identity_count, .expression_count = model.expression_count,
                                 .identity_weight = 0.5, .expression_weight = 0.5, .first_iteration = true,
                                 .lambda_initial = 1e-3};
    reference::lm_step(state, gram, rule);
    EXPECT_EQ(state.failed_solves, 0u);
    // For the linear model r(x) = r0 + J x, the step nearly cancels the residuals (the damping and the
    // regulariser keep it from doing so exactly). Rotation: the small-angle vector of the new pose.
    std::vector<double> x(n, 0.0);
    const glm::dmat3 dR = glm::dmat3(state.candidate_pose);
    x[0] = 0.5 * (dR[1][2] - dR[2][1]), x[1] = 0.5 * (dR[2][0] - dR[0][2]), x[2] = 0.5 * (dR[0][1] - dR[1][0]);
    for (int k = 0; k < 3; ++k) x[3 + k] = state.candidate_pose[3][k];
    for (uint32_t t = 0; t < model.target_count(); ++t) x[8 + t] = state.candidate_coefficients[t];
    double before = 0, after = 0;
    for (size_t r = 0; r < 400; ++r) {
        double res = rows[r * n + HEADON_FIT_RESIDUAL_COLUMN];
        before += res * res;
        for (uint32_t c = 0; c < n; ++c)
            if (c != HEADON_FIT_RESIDUAL_COLUMN) res += rows[r * n + c] * x[c];
        after += res * res;
    }
    for (uint32_t t = 0; t < model.target_count(); ++t) after += 0.5 * x[8 + t] * x[8 + t];
    EXPECT_LT(after, 0.01 * before) << "before " << before << " after " << after;
}

TEST(ProxyGrid, EveryVertexIsListedOnceInTheCellThatContainsIt) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-0.1f, 0.1f);
    std::vector<glm::vec3> points(500);
    for (auto& p : points) p = glm::vec3(u(rng), u(rng), 0.8f + u(rng));
    auto grid = build_proxy_grid(points, 0.01f);
    ASSERT_TRUE(grid.ok()) << grid.error().reason;
    ASSERT_EQ(grid->cell_vertices.size(), points.size());
    std::vector<int> seen(points.size(), 0);
    const glm::vec3 origin(grid->info.origin);
    for (uint32_t c = 0; c < grid->cell_count(); ++c)
        for (uint32_t k = grid->cell_start[c]; k < grid->cell_start[c + 1]; ++k) {
            const uint32_t v = grid->cell_vertices[k];
            ++seen[v];
            const glm::uvec3 cell(glm::floor((points[v] - origin) / 0.01f));
            EXPECT_EQ((cell.z * grid->info.size_y + cell.y) * grid->info.size_x + cell.x, c);
        }
    for (int s : seen) EXPECT_EQ(s, 1);
    EXPECT_FALSE(build_proxy_grid({}, 0.01f).ok());
    EXPECT_FALSE(build_proxy_grid(points, 0.0f).ok());
    EXPECT_FALSE(build_proxy_grid(points, 1e-6f).ok());  // far too many cells
}
