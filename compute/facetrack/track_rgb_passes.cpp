#include "compute/facetrack/track_rgb_passes.h"

#include <algorithm>
#include <cmath>

#include "compute/common/gpu_run.h"
#include "compute/common/pass_helpers.h"
#include "compute/face/blendshape_passes.h"
#include "compute/facetrack/track_passes.h"

namespace headon::facetrack {

namespace {

using graph::BufferHandle;
using graph::PassBuilder;
using graph::PassContext;
using graph::PassKind;

constexpr int k_jaw_count = 17;  // iBUG 0–16: the jaw contour

bool finite(glm::dvec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

}  // namespace

std::vector<shader::TrackLandmark2d> landmark_2d_records(const landmarks::LandmarkPoints& points,
                                                         const FaceTrackParams& params) {
    std::vector<shader::TrackLandmark2d> out(points.size());
    for (size_t l = 0; l < points.size(); ++l) {
        shader::TrackLandmark2d& r = out[l];
        r.pixel = glm::vec2(points[l]);
        r.weight = finite(points[l]) ? 1.0f : 0.0f;
        if (int(l) >= k_jaw_count || r.weight == 0.0f) continue;
        // The contour's direction: between the neighbours (one-sided at the ends).
        const size_t a = l == 0 ? 0 : l - 1, b = std::min<size_t>(l + 1, k_jaw_count - 1);
        const glm::dvec2 t = points[b] - points[a];
        const double length = glm::length(t);
        if (!finite(points[a]) || !finite(points[b]) || !(length > 1e-6)) {
            r.weight = 0.0f;  // no direction: the point would pull the jaw vertex onto the silhouette
            continue;
        }
        r.contour = 1.0f;
        r.tangent = glm::vec2(t / length);
        r.weight *= params.jaw_weight_fraction;
    }
    return out;
}

shader::TrackLandmark2dPush landmark_2d_push(const Intrinsics& camera, uint32_t landmark_count, uint32_t first_vertex,
                                             const FaceTrackParams& params) {
    shader::TrackLandmark2dPush push{};
    push.intrinsics = glm::vec4(float(camera.fx), float(camera.fy), float(camera.cx), float(camera.cy));
    push.landmark_count = landmark_count;
    push.first_vertex = first_vertex;
    push.robust_scale_px = params.landmark_robust_px;
    push.min_depth_m = 0.05f;  // nearer than 5 cm no face fits a webcam's view; also keeps 1/z² finite
    return push;
}

BufferHandle add_track_landmarks_2d(graph::FrameGraph& graph, BufferHandle state, BufferHandle positions,
                                    BufferHandle constraint_vertices, BufferHandle landmarks,
                                    const shader::TrackLandmark2dPush& push, const std::string& suffix,
                                    uint32_t constraint_count) {
    const gpu::ComputePipeline* pipeline =
        graph.compute_pipeline(passes::storage_buffers_pipeline("facetrack/landmarks_2d", 5, sizeof(push)));
    struct Data {
        BufferHandle state, positions, vertices, landmarks, out;
    };
    const uint32_t count = push.landmark_count;
    const uint32_t size = std::max({count, constraint_count, 1u});
    return graph
        .add_pass<Data>(
            "facetrack.landmarks_2d" + suffix, PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.state = b.read(state);
                d.positions = b.read(positions);
                d.vertices = b.read(constraint_vertices);
                d.landmarks = b.read(landmarks);
                d.out = b.write(b.create_buffer(
                    {.size = VkDeviceSize(size) * sizeof(shader::FitConstraint), .name = "facetrack.constraints"}));
            },
            [pipeline, push, count](const Data& d, PassContext& ctx) {
                ctx.dispatch(pipeline, {d.state, d.positions, d.vertices, d.landmarks, d.out}, push,
                             {(count + HEADON_FIT_WORKGROUP - 1) / HEADON_FIT_WORKGROUP, 1, 1});
            })
        .out;
}

BufferHandle add_track_photometric(graph::FrameGraph& graph, BufferHandle state, BufferHandle positions,
                                   BufferHandle constraint_vertices, BufferHandle appearance, BufferHandle frame,
                                   BufferHandle constraints, const shader::TrackPhotometricPush& push,
                                   const std::string& suffix) {
    const gpu::ComputePipeline* pipeline =
        graph.compute_pipeline(passes::storage_buffers_pipeline("facetrack/photometric", 6, sizeof(push)));
    struct Data {
        BufferHandle state, positions, vertices, appearance, frame, out;
    };
    const uint32_t count = push.vertex_count;
    return graph
        .add_pass<Data>(
            "facetrack.photometric" + suffix, PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.state = b.read(state);
                d.positions = b.read(positions);
                d.vertices = b.read(constraint_vertices);
                d.appearance = b.read(appearance);
                d.frame = b.read(frame);
                d.out = b.write(constraints, graph::Access::storage_read_write);  // the landmarks' entries stay
            },
            [pipeline, push, count](const Data& d, PassContext& ctx) {
                ctx.dispatch(pipeline, {d.state, d.positions, d.vertices, d.appearance, d.frame, d.out}, push,
                             {(count + HEADON_FIT_WORKGROUP - 1) / HEADON_FIT_WORKGROUP, 1, 1});
            })
        .out;
}

shader::TrackPhotometricPush photometric_push(const Intrinsics& camera, uint32_t vertex_count, uint32_t first_vertex,
                                              uint32_t first_constraint, float weight, const FaceTrackParams& params) {
    shader::TrackPhotometricPush push{};
    push.intrinsics = glm::vec4(float(camera.fx), float(camera.fy), float(camera.cx), float(camera.cy));
    push.width = uint32_t(camera.width);
    push.height = uint32_t(camera.height);
    push.vertex_count = vertex_count;
    push.first_vertex = first_vertex;
    push.first_constraint = first_constraint;
    // Normalised like the depth term: the stage's weight is the energy per (1 % intensity)² of RMS
    // residual, whatever the number of constraints.
    push.weight = vertex_count ? weight * 1e4f / float(3 * vertex_count) : 0.0f;
    push.robust_scale = params.photometric_robust;
    push.min_gradient = params.photometric_min_gradient;
    return push;
}

BufferHandle add_face_tracking_rgb(graph::FrameGraph& graph, const face::FaceModel& model,
                                   const face::FaceModelBuffers& model_buffers, const Intrinsics& camera,
                                   const RgbTrackProblem& problem, facefit::SolveBuffers& buffers,
                                   const std::vector<TrackStage>& stages, const FaceTrackParams& params,
                                   bool identity_free) {
    const facefit::FitLayout layout = identity_free ? facefit::full_fit_layout() : facefit::tracker_fit_layout(model);
    const uint32_t count = uint32_t(problem.landmarks.size());
    const bool photometric = problem.photometric_count > 0 && problem.frame_records &&
                             std::any_of(stages.begin(), stages.end(), [](const TrackStage& s) { return s.photometric_weight > 0; });
    BufferHandle appearance, frame;
    if (photometric) {
        appearance = gpu_run::upload(graph, "facetrack.appearance", problem.appearance);
        frame = gpu_run::upload(graph, "facetrack.frame", *problem.frame_records);
    }
    // As in RGB-D mode: with the identity fixed, a base mesh once a frame and the window per iteration.
    BufferHandle base;
    if (!identity_free) {
        std::vector<float> base_coefficients = problem.start_coefficients;
        std::fill(base_coefficients.begin() + std::min<size_t>(layout.first_target(), base_coefficients.size()),
                  base_coefficients.end(), 0.0f);
        base = face::add_blendshapes(graph, model_buffers,
                                     gpu_run::upload(graph, "facetrack.base_coefficients", base_coefficients));
    }
    // Only positions: the landmark term needs no normals.
    auto positions = [&](BufferHandle coefficients) {
        return identity_free ? face::add_blendshapes(graph, model_buffers, coefficients)
                             : face::add_blendshapes_window(graph, model_buffers, base, coefficients, layout.first_group);
    };
    const shader::TrackLandmark2dPush push = landmark_2d_push(camera, count, 0, params);
    BufferHandle constraints;
    for (size_t s = 0; s < stages.size(); ++s) {
        const TrackStage& stage = stages[s];
        // A stage's constraints: the landmarks, then (with a photometric weight) 3 per photometric vertex.
        const bool stage_photometric = photometric && stage.photometric_weight > 0;
        const uint32_t constraint_count = count + (stage_photometric ? 3 * problem.photometric_count : 0);
        const uint32_t rows = constraint_count * HEADON_FIT_ROWS_PER_CONSTRAINT;
        facefit::FitProblemBuffers fit_problem;
        fit_problem.constraint_vertices = problem.constraint_vertices;
        fit_problem.landmark_count = constraint_count;
        const shader::TrackPhotometricPush photometric_pc =
            photometric_push(camera, problem.photometric_count, count, count, stage.photometric_weight, params);
        std::vector<shader::TrackLandmark2d> records = problem.landmarks;
        for (auto& r : records) r.weight *= stage.landmark_px_weight;
        const BufferHandle landmark_buffer = gpu_run::upload(graph, "facetrack.landmarks_2d.s" + std::to_string(s), records);
        shader::FitSolvePush solve = stage_solve_push(model, params, stage, identity_free, layout);
        for (int i = 0; i <= stage.iterations; ++i) {
            const std::string suffix = ".r.s" + std::to_string(s) + ".i" + std::to_string(i);
            const BufferHandle mesh = positions(buffers.coefficients);
            constraints = add_track_landmarks_2d(graph, buffers.state, mesh, problem.constraint_vertices, landmark_buffer,
                                                 push, suffix, constraint_count);
            if (stage_photometric)
                constraints = add_track_photometric(graph, buffers.state, mesh, problem.constraint_vertices, appearance, frame,
                                                    constraints, photometric_pc, suffix);
            const BufferHandle jacobian = facefit::add_jacobian_rows(graph, model_buffers, fit_problem, buffers.state, mesh,
                                                                     constraints, suffix, layout);
            const BufferHandle gram = facefit::add_normal_equations(graph, jacobian, rows, suffix, layout);
            solve.first_iteration = i == 0 ? 1u : 0u;
            solve.last_iteration = i == stage.iterations ? 1u : 0u;
            facefit::add_lm_solve(graph, buffers, gram, solve, suffix, layout);
        }
    }
    return constraints;
}

}  // namespace headon::facetrack
