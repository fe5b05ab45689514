#include "compute/facetrack/track_passes.h"

#include <algorithm>
#include <cmath>

#include "compute/common/gpu_run.h"
#include "compute/common/pass_helpers.h"
#include "compute/facefit/face_fit.h"

namespace headon::facetrack {

namespace {

using graph::BufferHandle;
using graph::PassBuilder;
using graph::PassContext;
using graph::PassKind;

glm::uvec3 groups_for(uint32_t items) { return {(items + HEADON_FIT_WORKGROUP - 1) / HEADON_FIT_WORKGROUP, 1, 1}; }

float cos_deg(float degrees) { return std::cos(degrees * float(M_PI) / 180.0f); }

}  // namespace

std::vector<uint32_t> track_dense_vertices(const face::FaceModel& model, const FaceTrackParams& params) {
    facefit::FaceFitParams rule;
    rule.dense_stride = params.dense_stride;
    rule.forehead_limit_m = params.forehead_limit_m;
    return facefit::fit_dense_vertices(model, rule);
}

shader::FitSolvePush stage_solve_push(const face::FaceModel& model, const FaceTrackParams& params, const TrackStage& stage,
                                      bool identity_free, const facefit::FitLayout& layout) {
    shader::FitSolvePush solve{};
    solve.identity_count = model.identity_count;
    solve.expression_count = model.expression_count;
    solve.identity_weight = params.identity_weight * stage.prior_scale;
    solve.expression_weight = (identity_free ? params.identity_expression_weight : params.expression_weight) * stage.prior_scale;
    solve.lambda_initial = params.lambda_initial;
    solve.frozen_targets = identity_free ? 0u : model.identity_count;
    solve.first_target = layout.first_target();
    return solve;
}

shader::TrackCorrespondencePush correspondence_push(const depth::PyramidLevel& level, uint32_t dense_count,
                                                    uint32_t landmark_count, const TrackStage& stage,
                                                    const FaceTrackParams& params) {
    shader::TrackCorrespondencePush push{};
    const Intrinsics& k = level.intrinsics;
    push.intrinsics = glm::vec4(float(k.fx), float(k.fy), float(k.cx), float(k.cy));
    push.width = uint32_t(k.width);
    push.height = uint32_t(k.height);
    push.dense_count = dense_count;
    push.landmark_count = landmark_count;
    push.max_distance_m = stage.max_distance_m;
    push.min_normal_cos = cos_deg(stage.max_normal_angle_deg);
    push.point_weight = facefit::dense_constraint_weight(stage.point_weight, dense_count);
    push.plane_weight = facefit::dense_constraint_weight(stage.plane_weight, dense_count);
    push.robust_scale_m = stage.robust_scale_m;
    push.min_facing_cos = params.min_facing_cos;
    return push;
}

BufferHandle add_track_correspondences(graph::FrameGraph& graph, BufferHandle state, const face::FaceMesh& mesh,
                                       BufferHandle constraint_vertices, BufferHandle surface, BufferHandle landmarks,
                                       const shader::TrackCorrespondencePush& push, const std::string& suffix) {
    const gpu::ComputePipeline* pipeline =
        graph.compute_pipeline(passes::storage_buffers_pipeline("facetrack/correspondences", 7, sizeof(push)));
    struct Data {
        BufferHandle state, positions, normals, vertices, surface, landmarks, out;
    };
    const uint32_t count = push.dense_count + push.landmark_count;
    return graph
        .add_pass<Data>(
            "facetrack.correspondences" + suffix, PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.state = b.read(state);
                d.positions = b.read(mesh.positions);
                d.normals = b.read(mesh.normals);
                d.vertices = b.read(constraint_vertices);
                d.surface = b.read(surface);
                d.landmarks = b.read(landmarks);
                d.out = b.write(b.create_buffer(
                    {.size = VkDeviceSize(count) * sizeof(shader::FitConstraint), .name = "facetrack.constraints"}));
            },
            [pipeline, push, count](const Data& d, PassContext& ctx) {
                ctx.dispatch(pipeline, {d.state, d.positions, d.normals, d.vertices, d.surface, d.landmarks, d.out},
                             push, groups_for(count));
            })
        .out;
}

BufferHandle add_face_tracking(graph::FrameGraph& graph, const face::FaceModel& model,
                               const face::FaceModelBuffers& model_buffers, const depth::DepthPyramid& pyramid,
                               const TrackProblem& problem, facefit::SolveBuffers& buffers,
                               const std::vector<TrackStage>& stages, const FaceTrackParams& params,
                               bool identity_free) {
    // The identity's columns only while it is estimated; then the tracker's narrow rows.
    const facefit::FitLayout layout = identity_free ? facefit::full_fit_layout() : facefit::tracker_fit_layout(model);
    const uint32_t constraint_count = problem.dense_count + problem.landmark_count;
    const uint32_t rows = constraint_count * HEADON_FIT_ROWS_PER_CONSTRAINT;
    facefit::FitProblemBuffers fit_problem;  // what the face fit's Jacobian pass reads of its problem
    fit_problem.constraint_vertices = problem.constraint_vertices;
    fit_problem.dense_count = problem.dense_count;
    fit_problem.landmark_count = problem.landmark_count;
    // With the identity fixed, the mesh is a base (the targets before the window, once a frame) plus
    // the window's groups per iteration (face/blendshapes_window).
    BufferHandle base;
    if (!identity_free) {
        std::vector<float> base_coefficients = problem.start_coefficients;
        std::fill(base_coefficients.begin() + std::min<size_t>(layout.first_target(), base_coefficients.size()),
                  base_coefficients.end(), 0.0f);
        base = face::add_blendshapes(graph, model_buffers,
                                     gpu_run::upload(graph, "facetrack.base_coefficients", base_coefficients));
    }
    auto evaluate = [&](BufferHandle coefficients) {
        if (identity_free) return face::add_face_evaluation(graph, model_buffers, coefficients);
        face::FaceMesh mesh;
        mesh.positions = face::add_blendshapes_window(graph, model_buffers, base, coefficients, layout.first_group);
        mesh.normals = face::add_vertex_normals(graph, model_buffers,
                                                face::add_triangle_normals(graph, model_buffers, mesh.positions));
        return mesh;
    };
    BufferHandle constraints;
    for (size_t s = 0; s < stages.size(); ++s) {
        const TrackStage& stage = stages[s];
        const depth::PyramidLevel& level = pyramid.levels[size_t(std::min<int>(stage.level, int(pyramid.levels.size()) - 1))];
        std::vector<shader::FitConstraint> landmarks;
        for (const glm::vec4& l : problem.landmarks)
            landmarks.push_back({glm::vec4(glm::vec3(l), l.w * stage.landmark_weight * facefit::k_per_mm2), glm::vec4(0.0f)});
        if (landmarks.empty()) landmarks.push_back({});  // a buffer cannot be empty; nothing reads it
        const BufferHandle landmark_buffer =
            gpu_run::upload(graph, "facetrack.landmarks.s" + std::to_string(s), landmarks);
        const shader::TrackCorrespondencePush push =
            correspondence_push(level, problem.dense_count, problem.landmark_count, stage, params);
        shader::FitSolvePush solve = stage_solve_push(model, params, stage, identity_free, layout);
        // One more evaluation than steps: the last one only accepts or rejects the last step.
        for (int i = 0; i <= stage.iterations; ++i) {
            const std::string suffix = ".t.s" + std::to_string(s) + ".i" + std::to_string(i);
            const face::FaceMesh mesh = evaluate(buffers.coefficients);
            constraints = add_track_correspondences(graph, buffers.state, mesh, problem.constraint_vertices,
                                                    level.surface, landmark_buffer, push, suffix);
            const BufferHandle jacobian = facefit::add_jacobian_rows(graph, model_buffers, fit_problem, buffers.state,
                                                                     mesh.positions, constraints, suffix, layout);
            const BufferHandle gram = facefit::add_normal_equations(graph, jacobian, rows, suffix, layout);
            solve.first_iteration = i == 0 ? 1u : 0u;
            solve.last_iteration = i == stage.iterations ? 1u : 0u;
            facefit::add_lm_solve(graph, buffers, gram, solve, suffix, layout);
        }
    }
    return constraints;
}

}  // namespace headon::facetrack
