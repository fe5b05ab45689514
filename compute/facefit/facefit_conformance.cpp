#include "compute/facefit/facefit_conformance.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/common/gpu_run.h"
#include "compute/face/blendshape_passes.h"
#include "compute/face/blendshape_reference.h"
#include "compute/face/face_conformance.h"
#include "compute/facefit/face_fit.h"
#include "compute/facefit/facefit_passes.h"
#include "compute/facefit/facefit_reference.h"

namespace headon::facefit {

namespace {

using conformance::Check;
using conformance::ErrorStats;
using graph::BufferHandle;

// Tolerances (docs/accuracy.md states the measured errors beside them):
// - closest points: the GPU poses the vertex in float (|p| ≈ 0.8 m, rounding ~1e-7 m per operation)
//   and compares squared distances in float; 1 µm covers that and a near-tie resolved the other way;
// - Jacobian rows: a handful of float operations on values of the same magnitude: 1e-5 of the row's
//   largest entry;
// - normal equations: ~24 000 float products summed in order per entry, error ~√n·ε relative to
//   √(G_ii G_jj) (Cauchy–Schwarz bounds every entry by it): 1e-4;
// - the solve: a float Cholesky factorisation of the unit-diagonal 166-unknown system with λ = 1e-3,
//   whose condition number stays below ~1e4: 1e-2 of the step's largest component.
constexpr double k_closest_tol_m = 1e-6;
constexpr double k_jacobian_tol = 1e-5;
constexpr double k_gram_tol = 1e-4;
constexpr double k_solve_tol = 1e-2;

FaceFitKernelTimes g_times;

reference::Constraint to_double(const shader::FitConstraint& c) {
    return {glm::dvec3(c.target), double(c.target.w), glm::dvec3(c.normal), double(c.normal.w)};
}

}  // namespace

FaceFitKernelTimes last_facefit_kernel_times() { return g_times; }

FitScene make_fit_scene(const face::FaceModel& model, uint32_t seed) {
    // The "proxy": the model at a random identity and a mild expression, posed, head vertices only.
    FitScene scene;
    FitProblem& problem = scene.problem;
    std::vector<double>& truth = scene.truth;
    truth = face::random_coefficients(model, seed);
    for (uint32_t j = model.identity_count; j < model.target_count(); ++j) truth[j] *= 0.3;
    const std::vector<glm::dvec3> true_positions = face::reference::evaluate(model, truth);
    const std::vector<glm::dvec3> true_normals = face::reference::vertex_normals(model, true_positions);
    const glm::dmat4 true_pose = scene.true_pose = glm::translate(glm::dmat4(1.0), glm::dvec3(0.02, -0.04, 0.8)) *
                                 glm::rotate(glm::dmat4(1.0), glm::radians(12.0), glm::normalize(glm::dvec3(0.3, 1, 0.1)));
    std::vector<glm::vec3> proxy_points;
    for (const char* region : {"face", "head_and_neck"})
        for (uint32_t v : model.region_vertices(region)) {
            const glm::dvec3 p(true_pose * glm::dvec4(true_positions[v], 1.0));
            proxy_points.emplace_back(p);
            problem.proxy_points.emplace_back(glm::vec3(p), 1.0f);
            problem.proxy_normals.emplace_back(glm::vec3(glm::dmat3(true_pose) * true_normals[v]), 0.0f);
        }
    const FitStage stage = scene.stage = {.max_distance_m = 0.01f, .max_normal_angle_deg = 45};
    auto grid = build_proxy_grid(proxy_points, stage.max_distance_m);
    if (!grid) {
        scene.error = grid.error().reason;
        return scene;
    }
    problem.grid = std::move(*grid);
    problem.constraint_vertices = fit_dense_vertices(model, FaceFitParams{});
    problem.dense_count = uint32_t(problem.constraint_vertices.size());
    for (size_t l = 17; l < model.landmarks.multi_pie_68.size(); ++l) {
        const uint32_t v = model.landmarks.multi_pie_68[l];
        problem.constraint_vertices.push_back(v);
        problem.landmark_targets.emplace_back(glm::dvec3(true_pose * glm::dvec4(true_positions[v], 1.0)));
        problem.landmark_weights.push_back(1.0f);
    }
    scene.start_pose = glm::translate(true_pose, glm::dvec3(0.005, -0.003, 0.002)) *
                       glm::rotate(glm::dmat4(1.0), glm::radians(2.0), glm::dvec3(1, 0, 0));
    return scene;
}


std::vector<Check> check_facefit_kernels(gpu::Context& context, graph::TransientPool& pool,
                                         const face::FaceModel& model, uint32_t seed, const FitLayout& layout) {
    // The tracker's layout: its narrow rows, and the identity frozen at the truth's.
    const bool tracker = layout.first_group != 0 || layout.row_vec4s != HEADON_FIT_ROW_VEC4S;
    const std::string suffix = std::string(tracker ? ".track" : "") + ".seed" + std::to_string(seed);
    const uint32_t columns = layout.columns();
    std::vector<Check> checks;
    auto failed = [&](const std::string& reason) {
        checks.push_back({"facefit" + suffix, INFINITY, INFINITY, 0, false, "", reason});
        return checks;
    };
    auto gpu_model = face::FaceModelGpu::create(context, model);
    if (!gpu_model) return failed("model upload failed: " + gpu_model.error().reason);

    FitScene scene = make_fit_scene(model, seed);
    if (!scene.error.empty()) return failed(scene.error);
    FitProblem& problem = scene.problem;
    const FitStage stage = scene.stage;
    const glm::dmat4 start_pose = scene.start_pose;
    shader::FaceFitState initial{};
    initial.candidate_pose = glm::mat4(start_pose);
    initial.accepted_pose = initial.candidate_pose;
    std::vector<float> start_identity;
    if (tracker)
        for (uint32_t t = 0; t < model.identity_count; ++t) start_identity.push_back(float(scene.truth[t]));
    const std::vector<float> start_coefficients = face::pack_coefficients(model, start_identity, {});
    FaceFitParams params;
    shader::FitSolvePush solve = solve_push(model, params, stage, true);
    solve.first_target = layout.first_target();
    solve.frozen_targets = tracker ? model.identity_count : 0;

    std::vector<glm::vec4> positions, normals;
    std::vector<shader::FitConstraint> constraints;
    std::vector<float> rows, gram, coefficients;
    shader::FaceFitState state{};
    graph::Profile profile;
    {
        graph::FrameGraph g(&context, &pool);
        face::FaceModelBuffers model_buffers = gpu_model->import(g);
        const FitProblemBuffers problem_buffers = upload_fit_problem(g, problem);
        SolveBuffers buffers = create_solve_buffers(g, initial, start_coefficients, layout);
        const face::FaceMesh mesh = face::add_face_evaluation(g, model_buffers, buffers.coefficients);
        const BufferHandle landmarks = gpu_run::upload(g, "facefit.landmarks", landmark_constraints(problem, 20.0f));
        const BufferHandle c = add_closest_points(g, problem_buffers, buffers.state, mesh, landmarks,
                                                  closest_point_push(problem, stage), "");
        const BufferHandle j =
            add_jacobian_rows(g, model_buffers, problem_buffers, buffers.state, mesh.positions, c, "", layout);
        const BufferHandle n =
            add_normal_equations(g, j, problem.constraint_count() * HEADON_FIT_ROWS_PER_CONSTRAINT, "", layout);
        gpu_run::read_into(g, "readback.facefit.positions", mesh.positions, positions);
        gpu_run::read_into(g, "readback.facefit.normals", mesh.normals, normals);
        gpu_run::read_into(g, "readback.facefit.constraints", c, constraints);
        gpu_run::read_into(g, "readback.facefit.rows", j, rows);
        gpu_run::read_into(g, "readback.facefit.gram", n, gram);
        add_lm_solve(g, buffers, n, solve, "", layout);
        gpu_run::read_into(g, "readback.facefit.coefficients", buffers.coefficients, coefficients);
        g.add_readback("readback.facefit.state", buffers.state, [&state](const std::byte* data, size_t size) {
            if (size >= sizeof(state)) std::memcpy(&state, data, sizeof(state));
        });
        if (auto ok = g.compile(); !ok) return failed("graph: " + ok.error().reason);
        if (auto ok = g.execute(); !ok) return failed("GPU run failed: " + ok.error().reason);
        g_times = {g.profile().stage_ms("facefit.closest_points"), g.profile().stage_ms("facefit.jacobian"),
                   g.profile().stage_ms("facefit.normal_equations") + g.profile().stage_ms("facefit.gram_sum"),
                   g.profile().stage_ms("facefit.solve")};
    }
    const size_t row_count = size_t(problem.constraint_count()) * HEADON_FIT_ROWS_PER_CONSTRAINT;
    if (constraints.size() != problem.constraint_count() || rows.size() != row_count * columns ||
        gram.size() != size_t(columns) * columns || positions.size() != model.vertex_count())
        return failed("readback size mismatch");

    // Closest points, from the GPU's positions and normals.
    std::vector<glm::dvec3> gpu_positions, gpu_normals, points_d, normals_d;
    for (const glm::vec4& p : positions) gpu_positions.emplace_back(p);
    for (const glm::vec4& n : normals) gpu_normals.emplace_back(n);
    for (const glm::vec4& p : problem.proxy_points) points_d.emplace_back(p);
    for (const glm::vec4& n : problem.proxy_normals) normals_d.emplace_back(n);
    const shader::ClosestPointPush push = closest_point_push(problem, stage);
    std::vector<reference::Constraint> landmark_d;
    for (const auto& l : landmark_constraints(problem, 20.0f)) landmark_d.push_back(to_double(l));
    const glm::dmat4 pose_f(initial.candidate_pose);
    const std::vector<reference::Constraint> cpu_constraints = reference::closest_points(
        pose_f, gpu_positions, gpu_normals, problem.constraint_vertices, problem.dense_count, landmark_d, points_d,
        normals_d, {push.max_distance_m, push.min_normal_cos, push.point_weight, push.plane_weight, push.robust_scale_m});
    ErrorStats closest;
    size_t kept = 0, disagreements = 0;
    for (uint32_t i = 0; i < problem.dense_count; ++i) {
        const reference::Constraint g = to_double(constraints[i]), c = cpu_constraints[i];
        const bool g_kept = g.point_weight > 0, c_kept = c.point_weight > 0;
        if (g_kept != c_kept) {
            // Pruned by a hair on one side only: the distance or the normal test sits on its threshold.
            ++disagreements;
            closest.add(INFINITY);
            continue;
        }
        if (!g_kept) continue;
        ++kept;
        const glm::dvec3 p(pose_f * glm::dvec4(gpu_positions[problem.constraint_vertices[i]], 1.0));
        closest.add(glm::length(g.target - p) - glm::length(c.target - p));
    }
    checks.push_back(closest.check("facefit.closest_points" + suffix, k_closest_tol_m, "m",
                                   std::to_string(kept) + " of " + std::to_string(problem.dense_count) +
                                       " kept, " + std::to_string(disagreements) + " kept/pruned disagreements"));

    // Jacobian rows, from the GPU's constraints.
    std::vector<reference::Constraint> gpu_constraints;
    for (const auto& c : constraints) gpu_constraints.push_back(to_double(c));
    const std::vector<double> cpu_rows =
        reference::jacobian_rows(model, pose_f, gpu_positions, problem.constraint_vertices, gpu_constraints, layout);
    ErrorStats jacobian;
    for (size_t r = 0; r < row_count; ++r) {
        double scale = 0;
        for (uint32_t k = 0; k < columns; ++k) scale = std::max(scale, std::abs(cpu_rows[r * columns + k]));
        if (scale == 0) continue;
        for (uint32_t k = 0; k < columns; ++k)
            jacobian.add((double(rows[r * columns + k]) - cpu_rows[r * columns + k]) / scale);
    }
    checks.push_back(jacobian.check("facefit.jacobian" + suffix, k_jacobian_tol, "relative",
                                    std::to_string(row_count) + " rows of " + std::to_string(columns)));

    // Normal equations, from the GPU's rows.
    const std::vector<double> rows_d(rows.begin(), rows.end());
    const std::vector<double> cpu_gram = reference::normal_equations(rows_d, columns);
    const std::vector<double> gpu_gram(gram.begin(), gram.end());
    ErrorStats normal;
    const uint32_t n = columns;
    for (uint32_t i = 0; i < n; ++i)
        for (uint32_t j = 0; j < n; ++j) {
            const double scale = std::sqrt(cpu_gram[i * n + i] * cpu_gram[j * n + j]);
            if (scale == 0) continue;
            normal.add((gpu_gram[i * n + j] - cpu_gram[i * n + j]) / scale);
        }
    checks.push_back(normal.check("facefit.normal_equations" + suffix, k_gram_tol, "relative",
                                  std::to_string(n) + "² entries"));

    // The LM step, from the GPU's Gram matrix.
    reference::LmState cpu;
    cpu.accepted_pose = cpu.candidate_pose = pose_f;
    cpu.accepted.assign(HEADON_FACE_MAX_TARGETS, 0.0);
    for (size_t t = 0; t < start_identity.size(); ++t) cpu.accepted[t] = double(start_identity[t]);
    cpu.candidate_coefficients = cpu.accepted;
    reference::lm_step(cpu, gpu_gram,
                       {.identity_count = solve.identity_count, .expression_count = solve.expression_count,
                        .identity_weight = solve.identity_weight, .expression_weight = solve.expression_weight,
                        .first_iteration = true, .lambda_initial = solve.lambda_initial,
                        .frozen_targets = solve.frozen_targets, .layout = layout});
    // The step in pose (rotation vector of ΔR, Δt) and coefficients, GPU against CPU.
    const glm::dmat4 gpu_pose(state.candidate_pose);
    std::vector<double> step_cpu, step_gpu;
    auto rotation_vector = [&](const glm::dmat4& m) {
        const glm::dmat3 d = glm::dmat3(m) * glm::transpose(glm::dmat3(pose_f));
        return 0.5 * glm::dvec3(d[1][2] - d[2][1], d[2][0] - d[0][2], d[0][1] - d[1][0]);  // small angles
    };
    const glm::dvec3 w_cpu = rotation_vector(cpu.candidate_pose), w_gpu = rotation_vector(gpu_pose);
    const glm::dvec3 t_cpu = glm::dvec3(cpu.candidate_pose[3] - pose_f[3]), t_gpu = glm::dvec3(gpu_pose[3] - pose_f[3]);
    for (int k = 0; k < 3; ++k) {
        step_cpu.insert(step_cpu.end(), {w_cpu[k], t_cpu[k]});
        step_gpu.insert(step_gpu.end(), {w_gpu[k], t_gpu[k]});
    }
    for (uint32_t t = 0; t < model.target_count(); ++t) {
        // Steps, not values: a frozen identity's values would hide the expressions' steps.
        const double start = t < start_coefficients.size() ? double(start_coefficients[t]) : 0.0;
        step_cpu.push_back(cpu.candidate_coefficients[t] - start);
        step_gpu.push_back(coefficients.size() > t ? double(coefficients[t]) - start : NAN);
    }
    double largest = 0;
    for (double v : step_cpu) largest = std::max(largest, std::abs(v));
    ErrorStats step;
    for (size_t k = 0; k < step_cpu.size(); ++k) step.add(largest > 0 ? (step_gpu[k] - step_cpu[k]) / largest : NAN);
    checks.push_back(step.check("facefit.solve" + suffix, k_solve_tol, "relative",
                                std::string(state.failed_solves ? "GPU solve failed, " : "") + "largest step component " +
                                    std::to_string(largest)));
    return checks;
}

}  // namespace headon::facefit
