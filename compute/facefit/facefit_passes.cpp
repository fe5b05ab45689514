#include "compute/facefit/facefit_passes.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "compute/common/gpu_run.h"
#include "compute/common/pass_helpers.h"

namespace headon::facefit {

namespace {

using graph::Access;
using graph::BufferHandle;
using graph::PassBuilder;
using graph::PassContext;
using graph::PassKind;
using passes::storage_buffers_pipeline;

uint32_t gram_chunks(uint32_t row_count) {
    return std::max(1u, (row_count + HEADON_FIT_ROWS_PER_CHUNK - 1) / HEADON_FIT_ROWS_PER_CHUNK);
}

glm::uvec3 groups_for(uint32_t items) { return {(items + HEADON_FIT_WORKGROUP - 1) / HEADON_FIT_WORKGROUP, 1, 1}; }

VkDeviceSize gram_bytes(const FitLayout& layout) { return VkDeviceSize(layout.columns()) * layout.columns() * sizeof(float); }
VkDeviceSize scratch_bytes(const FitLayout& layout) {
    return VkDeviceSize(layout.unknowns() + 1) * layout.unknowns() * sizeof(float);
}
std::string shader(const FitLayout& layout, const char* name) { return std::string(layout.shader_stage) + "/" + name; }

}  // namespace

FitProblemBuffers upload_fit_problem(graph::FrameGraph& graph, const FitProblem& problem) {
    FitProblemBuffers b;
    b.constraint_vertices = gpu_run::upload(graph, "facefit.constraint_vertices", problem.constraint_vertices);
    b.grid = graph.upload_new_buffer("facefit.grid", &problem.grid.info, sizeof(problem.grid.info));
    b.cell_start = gpu_run::upload(graph, "facefit.cell_start", problem.grid.cell_start);
    b.cell_vertices = gpu_run::upload(graph, "facefit.cell_vertices", problem.grid.cell_vertices);
    b.proxy_points = gpu_run::upload(graph, "facefit.proxy_points", problem.proxy_points);
    b.proxy_normals = gpu_run::upload(graph, "facefit.proxy_normals", problem.proxy_normals);
    b.dense_count = problem.dense_count;
    b.landmark_count = problem.landmark_count();
    return b;
}

std::vector<shader::FitConstraint> landmark_constraints(const FitProblem& problem, float landmark_weight_per_mm2) {
    std::vector<shader::FitConstraint> out;
    out.reserve(problem.landmark_count());
    for (uint32_t i = 0; i < problem.landmark_count(); ++i)
        out.push_back({glm::vec4(problem.landmark_targets[i],
                                 problem.landmark_weights[i] * landmark_weight_per_mm2 * k_per_mm2),
                       glm::vec4(0.0f)});
    return out;
}

shader::ClosestPointPush closest_point_push(const FitProblem& problem, const FitStage& stage) {
    shader::ClosestPointPush push{};
    push.dense_count = problem.dense_count;
    push.landmark_count = problem.landmark_count();
    push.max_distance_m = stage.max_distance_m;
    push.min_normal_cos = std::cos(stage.max_normal_angle_deg * float(M_PI) / 180.0f);
    push.point_weight = dense_constraint_weight(stage.point_weight, problem.dense_count);
    push.plane_weight = dense_constraint_weight(stage.plane_weight, problem.dense_count);
    push.robust_scale_m = stage.robust_scale_m;
    return push;
}

shader::FitSolvePush solve_push(const face::FaceModel& model, const FaceFitParams& params, const FitStage& stage,
                                bool first_iteration) {
    shader::FitSolvePush push{};
    push.identity_count = model.identity_count;
    push.expression_count = model.expression_count;
    push.identity_weight = params.identity_weight * stage.prior_scale;
    push.expression_weight = params.expression_weight * stage.prior_scale;
    push.first_iteration = first_iteration ? 1u : 0u;
    push.lambda_initial = params.lambda_initial;
    return push;
}

BufferHandle add_closest_points(graph::FrameGraph& graph, const FitProblemBuffers& problem, BufferHandle state,
                                const face::FaceMesh& mesh, BufferHandle landmarks,
                                const shader::ClosestPointPush& push, const std::string& suffix) {
    const gpu::ComputePipeline* pipeline =
        graph.compute_pipeline(storage_buffers_pipeline("facefit/closest_points", 11, sizeof(push)));
    struct Data {
        BufferHandle state, positions, normals, vertices, grid, cell_start, cell_vertices, points, point_normals,
            landmarks, out;
    };
    const uint32_t count = problem.dense_count + problem.landmark_count;
    return graph
        .add_pass<Data>(
            "facefit.closest_points" + suffix, PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.state = b.read(state);
                d.positions = b.read(mesh.positions);
                d.normals = b.read(mesh.normals);
                d.vertices = b.read(problem.constraint_vertices);
                d.grid = b.read(problem.grid);
                d.cell_start = b.read(problem.cell_start);
                d.cell_vertices = b.read(problem.cell_vertices);
                d.points = b.read(problem.proxy_points);
                d.point_normals = b.read(problem.proxy_normals);
                d.landmarks = b.read(landmarks);
                d.out = b.write(b.create_buffer(
                    {.size = VkDeviceSize(count) * sizeof(shader::FitConstraint), .name = "facefit.constraints"}));
            },
            [pipeline, push, count](const Data& d, PassContext& ctx) {
                ctx.dispatch(pipeline,
                             {d.state, d.positions, d.normals, d.vertices, d.grid, d.cell_start, d.cell_vertices,
                              d.points, d.point_normals, d.landmarks, d.out},
                             push, groups_for(count));
            })
        .out;
}

BufferHandle add_jacobian_rows(graph::FrameGraph& graph, const face::FaceModelBuffers& model,
                               const FitProblemBuffers& problem, BufferHandle state, BufferHandle positions,
                               BufferHandle constraints, const std::string& suffix, const FitLayout& layout) {
    shader::JacobianPush push{};
    push.constraint_count = problem.dense_count + problem.landmark_count;
    push.vertex_count = model.vertex_count;
    push.first_group = layout.first_group;
    const std::string name = shader(layout, "jacobian");
    const gpu::ComputePipeline* pipeline = graph.compute_pipeline(storage_buffers_pipeline(name.c_str(), 7, sizeof(push)));
    struct Data {
        BufferHandle state, positions, vertices, constraints, deltas, scales, out;
    };
    const VkDeviceSize bytes = VkDeviceSize(push.constraint_count) * HEADON_FIT_ROWS_PER_CONSTRAINT *
                               layout.columns() * sizeof(float);
    return graph
        .add_pass<Data>(
            "facefit.jacobian" + suffix, PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.state = b.read(state);
                d.positions = b.read(positions);
                d.vertices = b.read(problem.constraint_vertices);
                d.constraints = b.read(constraints);
                d.deltas = b.read(model.deltas);
                d.scales = b.read(model.scales);
                d.out = b.write(b.create_buffer({.size = bytes, .name = "facefit.rows"}));
            },
            [pipeline, push](const Data& d, PassContext& ctx) {
                ctx.dispatch(pipeline, {d.state, d.positions, d.vertices, d.constraints, d.deltas, d.scales, d.out},
                             push, groups_for(push.constraint_count));
            })
        .out;
}

BufferHandle add_normal_equations(graph::FrameGraph& graph, BufferHandle rows, uint32_t row_count,
                                  const std::string& suffix, const FitLayout& layout) {
    shader::NormalEquationsPush push{};
    push.row_count = row_count;
    push.rows_per_chunk = HEADON_FIT_ROWS_PER_CHUNK;
    const uint32_t chunks = gram_chunks(row_count);
    const std::string partial_name = shader(layout, "normal_equations"), sum_name = shader(layout, "gram_sum");
    const gpu::ComputePipeline* partial_pipeline =
        graph.compute_pipeline(storage_buffers_pipeline(partial_name.c_str(), 2, sizeof(push)));
    const gpu::ComputePipeline* sum_pipeline = graph.compute_pipeline(storage_buffers_pipeline(sum_name.c_str(), 2, sizeof(push)));
    const uint32_t blocks = layout.upper_blocks();
    const VkDeviceSize gram_size = gram_bytes(layout);
    struct Data {
        BufferHandle in, out;
    };
    const BufferHandle partials =
        graph
            .add_pass<Data>(
                "facefit.normal_equations" + suffix, PassKind::compute,
                [&](PassBuilder& b, Data& d) {
                    d.in = b.read(rows);
                    d.out = b.write(b.create_buffer(
                        {.size = VkDeviceSize(chunks) * blocks * 16 * sizeof(float), .name = "facefit.gram_partials"}));
                },
                [partial_pipeline, push, chunks, blocks](const Data& d, PassContext& ctx) {
                    ctx.dispatch(partial_pipeline, {d.in, d.out}, push, {groups_for(blocks).x, chunks, 1});
                })
            .out;
    return graph
        .add_pass<Data>(
            "facefit.gram_sum" + suffix, PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.in = b.read(partials);
                d.out = b.write(b.create_buffer({.size = gram_size, .name = "facefit.gram"}));
            },
            [sum_pipeline, push, blocks](const Data& d, PassContext& ctx) {
                ctx.dispatch(sum_pipeline, {d.in, d.out}, push, groups_for(blocks * 16));
            })
        .out;
}

SolveBuffers create_solve_buffers(graph::FrameGraph& graph, const shader::FaceFitState& initial_state,
                                  const std::vector<float>& initial_coefficients, const FitLayout& layout) {
    SolveBuffers b;
    b.state = graph.upload_new_buffer("facefit.state", &initial_state, sizeof(initial_state));
    b.coefficients = gpu_run::upload(graph, "facefit.coefficients", initial_coefficients);
    // Written by the first (accepting) solve before anything reads them; zeroed so that no pass
    // reads a transient nothing wrote.
    const std::vector<float> zero_gram(size_t(gram_bytes(layout) / sizeof(float)), 0.0f);
    const std::vector<float> zero_scratch(size_t(scratch_bytes(layout) / sizeof(float)), 0.0f);
    b.accepted_gram = gpu_run::upload(graph, "facefit.accepted_gram", zero_gram);
    b.scratch = gpu_run::upload(graph, "facefit.scratch", zero_scratch);
    return b;
}

void add_lm_solve(graph::FrameGraph& graph, SolveBuffers& buffers, BufferHandle gram, const shader::FitSolvePush& push,
                  const std::string& suffix, const FitLayout& layout) {
    const std::string name = shader(layout, "solve");
    const gpu::ComputePipeline* pipeline = graph.compute_pipeline(storage_buffers_pipeline(name.c_str(), 5, sizeof(push)));
    struct Data {
        BufferHandle state, gram, accepted_gram, scratch, coefficients;
    };
    const Data& d = graph.add_pass<Data>(
        "facefit.solve" + suffix, PassKind::compute,
        [&](PassBuilder& b, Data& d) {
            d.gram = b.read(gram);
            d.state = b.write(buffers.state, Access::storage_read_write);
            d.accepted_gram = b.write(buffers.accepted_gram, Access::storage_read_write);
            d.scratch = b.write(buffers.scratch, Access::storage_read_write);
            d.coefficients = b.write(buffers.coefficients, Access::storage_read_write);
        },
        [pipeline, push](const Data& d, PassContext& ctx) {
            ctx.dispatch(pipeline, {d.state, d.gram, d.accepted_gram, d.scratch, d.coefficients}, push, {1, 1, 1});
        });
    buffers.state = d.state;
    buffers.accepted_gram = d.accepted_gram;
    buffers.scratch = d.scratch;
    buffers.coefficients = d.coefficients;
}

void add_face_fit(graph::FrameGraph& graph, const face::FaceModel& model, const face::FaceModelBuffers& model_buffers,
                  const FitProblem& problem, const FitProblemBuffers& problem_buffers, SolveBuffers& buffers,
                  const FaceFitParams& params) {
    const uint32_t rows = problem.constraint_count() * HEADON_FIT_ROWS_PER_CONSTRAINT;
    for (size_t s = 0; s < params.stages.size(); ++s) {
        const FitStage& stage = params.stages[s];
        const BufferHandle landmarks = gpu_run::upload(graph, "facefit.landmarks.s" + std::to_string(s),
                                                       landmark_constraints(problem, stage.landmark_weight));
        const shader::ClosestPointPush closest = closest_point_push(problem, stage);
        // One more evaluation than steps: the last one only accepts or rejects the last step.
        for (int i = 0; i <= stage.iterations; ++i) {
            const std::string suffix = ".s" + std::to_string(s) + ".i" + std::to_string(i);
            const face::FaceMesh mesh = face::add_face_evaluation(graph, model_buffers, buffers.coefficients);
            const BufferHandle constraints =
                add_closest_points(graph, problem_buffers, buffers.state, mesh, landmarks, closest, suffix);
            const BufferHandle jacobian =
                add_jacobian_rows(graph, model_buffers, problem_buffers, buffers.state, mesh.positions, constraints, suffix);
            const BufferHandle gram = add_normal_equations(graph, jacobian, rows, suffix);
            shader::FitSolvePush push = solve_push(model, params, stage, i == 0);
            push.last_iteration = i == stage.iterations ? 1u : 0u;
            add_lm_solve(graph, buffers, gram, push, suffix);
        }
    }
}

}  // namespace headon::facefit

