#include "compute/facefit/face_fit.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "compute/common/gpu_run.h"
#include "compute/eval/trajectory_metrics.h"
#include "compute/face/blendshape_reference.h"
#include "compute/facefit/facefit_passes.h"

namespace headon::facefit {

namespace {

using graph::BufferHandle;

std::vector<uint32_t> dense_vertices(const face::FaceModel& model, int stride, float forehead_limit_m) {
    std::vector<uint32_t> all;
    if (auto it = model.vertex_sets.find("fitting"); it != model.vertex_sets.end() && !it->second.empty())
        all = it->second;
    else
        all = model.region_vertices("face");
    std::vector<uint32_t> out;
    // The brows' mean height (landmarks 17–26) in model space, where y points down.
    double brow = 0;
    for (int l = 17; l <= 26; ++l) brow += model.neutral[model.landmarks.multi_pie_68[size_t(l)]].y / 10.0;
    for (size_t i = 0; i < all.size(); i += size_t(std::max(stride, 1)))
        if (model.neutral[all[i]].y > brow - forehead_limit_m) out.push_back(all[i]);
    return out;
}

}  // namespace

std::vector<uint32_t> fit_dense_vertices(const face::FaceModel& model, const FaceFitParams& params) {
    return dense_vertices(model, params.dense_stride, params.forehead_limit_m);
}

std::vector<glm::dvec3> posed_model(const face::FaceModel& model, const std::vector<double>& identity,
                                    const std::vector<double>& expression, const glm::dmat4& model_to_proxy) {
    std::vector<double> c(model.target_count(), 0.0);
    for (size_t i = 0; i < identity.size() && i < model.identity_count; ++i) c[i] = identity[i];
    for (size_t j = 0; j < expression.size() && j < model.expression_count; ++j) c[model.identity_count + j] = expression[j];
    std::vector<glm::dvec3> v = face::reference::evaluate(model, c);
    for (glm::dvec3& p : v) p = glm::dvec3(model_to_proxy * glm::dvec4(p, 1.0));
    return v;
}

Result<FaceFitResult> fit_face_model(gpu::Context& context, const face::FaceModel& model,
                                     face::FaceModelGpu& model_gpu, const FaceFitInput& input,
                                     const FaceFitParams& params) {
    const io::TriangleMesh& proxy = *input.proxy;
    if (proxy.normals.size() != proxy.positions.size() || proxy.positions.empty())
        return make_error("face fit: the proxy mesh needs vertex normals");
    const std::vector<uint32_t>& lm_vertices = model.landmarks.multi_pie_68;
    if (input.landmarks.size() != lm_vertices.size() || input.landmark_weights.size() != lm_vertices.size())
        return make_error("face fit: expected " + std::to_string(lm_vertices.size()) + " landmarks");

    FitProblem problem;
    auto grid = build_proxy_grid(proxy.positions, params.grid_cell_m());
    if (!grid) return grid.error();
    problem.grid = std::move(*grid);
    for (size_t v = 0; v < proxy.positions.size(); ++v) {
        problem.proxy_points.emplace_back(proxy.positions[v], 1.0f);
        const glm::vec3 n = proxy.normals[v];
        const float len = glm::length(n);
        problem.proxy_normals.emplace_back(len > 0 ? n / len : glm::vec3(0.0f), 0.0f);
    }
    problem.constraint_vertices = fit_dense_vertices(model, params);
    problem.dense_count = uint32_t(problem.constraint_vertices.size());

    // The rigid start: the mean face's landmark vertices onto the lifted landmarks.
    std::vector<glm::dvec3> from, to;
    for (size_t l = 0; l < lm_vertices.size(); ++l) {
        if (!(input.landmark_weights[l] > 0)) continue;
        problem.constraint_vertices.push_back(lm_vertices[l]);
        problem.landmark_targets.emplace_back(input.landmarks[l]);
        problem.landmark_weights.push_back(float(input.landmark_weights[l]));
        from.push_back(glm::dvec3(model.neutral[lm_vertices[l]]));
        to.push_back(input.landmarks[l]);
    }
    if (from.size() < 6)
        return make_error("face fit: only " + std::to_string(from.size()) +
                          " landmarks could be placed on the proxy (at least 6 are needed)");
    FaceFitResult result;
    result.initial_model_to_proxy = eval::align_rigid(from, to);
    result.dense_constraints = problem.dense_count;

    if (input.initial_pose) result.initial_model_to_proxy = *input.initial_pose;
    shader::FaceFitState initial{};
    initial.candidate_pose = glm::mat4(result.initial_model_to_proxy);
    initial.accepted_pose = initial.candidate_pose;
    const std::vector<float> identity(input.initial_identity.begin(),
                                      input.initial_identity.begin() +
                                          long(std::min<size_t>(input.initial_identity.size(), model.identity_count)));
    const std::vector<float> expression(input.initial_expression.begin(),
                                        input.initial_expression.begin() +
                                            long(std::min<size_t>(input.initial_expression.size(), model.expression_count)));
    const std::vector<float> coefficients = face::pack_coefficients(model, identity, expression);

    shader::FaceFitState state{};
    std::vector<shader::FitConstraint> constraints;
    graph::TransientPool pool(context);
    graph::FrameGraph graph(&context, &pool);
    face::FaceModelBuffers model_buffers = model_gpu.import(graph);
    const FitProblemBuffers problem_buffers = upload_fit_problem(graph, problem);
    SolveBuffers buffers = create_solve_buffers(graph, initial, coefficients);
    add_face_fit(graph, model, model_buffers, problem, problem_buffers, buffers, params);
    // One more correspondence search at the result, to report how much of the face found the proxy.
    {
        const face::FaceMesh mesh = face::add_face_evaluation(graph, model_buffers, buffers.coefficients);
        const BufferHandle landmarks = gpu_run::upload(graph, "facefit.landmarks.final",
                                                       landmark_constraints(problem, params.stages.back().landmark_weight));
        const BufferHandle final_constraints =
            add_closest_points(graph, problem_buffers, buffers.state, mesh, landmarks,
                               closest_point_push(problem, params.stages.back()), ".final");
        gpu_run::read_into(graph, "readback.facefit.constraints", final_constraints, constraints);
    }
    graph.add_readback("readback.facefit.state", buffers.state, [&state](const std::byte* data, size_t size) {
        if (size >= sizeof(state)) std::memcpy(&state, data, sizeof(state));
    });
    if (auto ok = graph.compile(); !ok) return ok.error();
    if (auto ok = graph.execute(); !ok) return ok.error();
    result.gpu_ms = graph.profile().total_ms();
    for (const char* prefix : {"face.", "facefit.closest_points", "facefit.jacobian", "facefit.normal_equations", "facefit.gram_sum",
                               "facefit.solve"})
        result.pass_ms.emplace_back(prefix, graph.profile().stage_ms(prefix));

    result.model_to_proxy = glm::dmat4(state.accepted_pose);
    result.identity.assign(state.accepted, state.accepted + model.identity_count);
    result.expression.assign(state.accepted + model.identity_count,
                             state.accepted + model.identity_count + model.expression_count);
    result.energy = state.accepted_energy;
    result.accepted_steps = state.accepted_steps;
    result.rejected_steps = state.rejected_steps;
    result.failed_solves = state.failed_solves;
    result.iterations = state.iterations;
    for (uint32_t i = 0; i < problem.dense_count && i < constraints.size(); ++i)
        result.dense_kept += constraints[i].target.w > 0 ? 1u : 0u;

    const std::vector<glm::dvec3> posed = posed_model(model, result.identity, result.expression, result.model_to_proxy);
    double sum = 0;
    for (size_t i = 0; i < from.size(); ++i) {
        const glm::dvec3 d = posed[problem.constraint_vertices[problem.dense_count + i]] - to[i];
        sum += glm::dot(d, d);
    }
    result.landmark_rms_mm = 1000.0 * std::sqrt(sum / double(from.size()));
    return result;
}

}  // namespace headon::facefit
