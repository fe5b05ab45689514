#include "compute/facetrack/face_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "common/facefit_interface.h"
#include "compute/common/gpu_run.h"
#include "compute/depth/depth_upload.h"
#include "compute/eval/trajectory_metrics.h"
#include "compute/facefit/facefit_passes.h"
#include "compute/facetrack/landmark_start.h"
#include "compute/facetrack/track_passes.h"
#include "compute/facetrack/track_rgb_passes.h"
#include "engine/graph/frame_graph.h"

namespace headon::facetrack {

namespace {

constexpr int k_first_lifted = 17;  // iBUG 0–16 are the jaw contour: silhouette points, not vertices

}  // namespace

std::vector<glm::vec4> lift_landmarks_by_depth(const landmarks::LandmarkPoints& points, const Image<uint16_t>& depth_mm,
                                               const Intrinsics& k, int radius, double depth_scale) {
    std::vector<glm::vec4> out;
    std::vector<uint16_t> window;
    for (size_t l = k_first_lifted; l < points.size(); ++l) {
        const glm::dvec2 p = points[l];
        const int x = int(std::floor(p.x)), y = int(std::floor(p.y));
        window.clear();
        for (int dy = -radius; dy <= radius; ++dy)
            for (int dx = -radius; dx <= radius; ++dx) {
                const int u = x + dx, v = y + dy;
                if (u < 0 || v < 0 || u >= depth_mm.width || v >= depth_mm.height) continue;
                const uint16_t d = depth_mm.at(u, v);
                if (d > 0) window.push_back(d);
            }
        if (window.empty() || !std::isfinite(p.x) || !std::isfinite(p.y)) {
            out.emplace_back(0.0f);
            continue;
        }
        std::nth_element(window.begin(), window.begin() + long(window.size() / 2), window.end());
        const double z = double(window[window.size() / 2]) * depth_scale;
        // The landmark's own sub-pixel position, at the window's depth.
        const glm::dvec3 q(((p.x - k.cx) / k.fx) * z, ((p.y - k.cy) / k.fy) * z, z);
        out.emplace_back(glm::vec3(q), 1.0f);
    }
    return out;
}

FaceTracker::FaceTracker(gpu::Context& context, const face::FaceModel& model, face::FaceModelGpu& model_gpu,
                         const Intrinsics& depth, const FaceTrackParams& params)
    : m_context(context), m_model(model), m_model_gpu(model_gpu), m_depth(depth), m_params(params), m_pool(context) {}

Result<std::unique_ptr<FaceTracker>> FaceTracker::create(gpu::Context& context, const face::FaceModel& model,
                                                         face::FaceModelGpu& model_gpu, const Intrinsics& depth,
                                                         const FaceTrackParams& params) {
    if (params.rgb_only) {
        if (!(depth.fx > 0 && depth.fy > 0) || depth.width <= 0 || depth.height <= 0)
            return make_error("face tracking: the colour camera's intrinsics are invalid");
        if (params.rgb_stages.empty() || params.rgb_start_stages.empty())
            return make_error("face tracking: the RGB-only parameters have no stages");
        for (const auto* stages : {&params.rgb_stages, &params.rgb_start_stages})
            for (const TrackStage& s : *stages)
                if (s.iterations < 1 || !(s.landmark_px_weight > 0))
                    return make_error("face tracking: an RGB-only stage needs at least one iteration and a landmark weight");
    } else {
        if (auto ok = depth::validate(params.depth, depth); !ok) return ok.error();
        if (params.stages.empty() || params.start_stages.empty())
            return make_error("face tracking: the parameters have no stages");
        for (const auto* stages : {&params.stages, &params.start_stages})
            for (const TrackStage& s : *stages)
                if (s.level < 0 || s.level >= params.depth.levels || s.iterations < 1)
                    return make_error("face tracking: a stage's level must lie in [0, " + std::to_string(params.depth.levels) +
                                      ") and it needs at least one iteration");
    }
    if (!facefit::tracker_layout_fits(model))
        return make_error("face tracking: the face model's " + std::to_string(model.expression_count) +
                          " expressions do not fit the tracker's rows of " + std::to_string(HEADON_TRACK_GROUPS) + " target groups");
    if (model.landmarks.multi_pie_68.size() != size_t(landmarks::kLandmarkCount))
        return make_error("face tracking: the face model has no 68 landmark vertices");
    std::unique_ptr<FaceTracker> t(new FaceTracker(context, model, model_gpu, depth, params));
    for (size_t l = k_first_lifted; l < model.landmarks.multi_pie_68.size(); ++l)
        t->m_landmark_vertices.push_back(model.landmarks.multi_pie_68[l]);
    // The constraints' vertices never change: uploaded with the first frame only. RGB-only: the 68
    // landmark vertices (the jaw's too: a contour term); RGB-D: the dense ones, then landmarks 17–67.
    std::vector<uint32_t> vertices = model.landmarks.multi_pie_68;
    if (params.rgb_only) {
        std::vector<uint32_t> photometric;
        const std::vector<uint32_t> dense = track_dense_vertices(model, params);
        for (size_t i = 0; i < dense.size(); i += size_t(std::max(1, params.photometric_stride))) photometric.push_back(dense[i]);
        for (uint32_t v : photometric) vertices.insert(vertices.end(), 3, v);
        t->m_photometric = std::make_unique<PhotometricModel>(photometric, params.albedo_frames, params.photometric_facing_cos);
    } else {
        t->m_dense = track_dense_vertices(model, params);
        vertices = t->m_dense;
        vertices.insert(vertices.end(), t->m_landmark_vertices.begin(), t->m_landmark_vertices.end());
    }
    auto buffer = passes::PersistentBuffer::create(context, vertices.size() * sizeof(uint32_t), "facetrack.constraint_vertices");
    if (!buffer) return buffer.error();
    buffer->set(vertices);
    t->m_constraint_vertices = std::move(*buffer);
    t->m_coefficients = face::pack_coefficients(model, {}, {});
    return t;
}

std::optional<glm::dmat4> FaceTracker::rigid_start(const std::vector<glm::vec4>& lifted) const {
    std::vector<glm::dvec3> from, to;
    for (size_t i = 0; i < lifted.size(); ++i) {
        if (!(lifted[i].w > 0)) continue;
        const uint32_t v = m_landmark_vertices[i];
        glm::dvec3 p(m_model.neutral[v]);
        for (uint32_t t = 0; t < m_model.identity_count; ++t)
            if (m_coefficients[t] != 0.0f) p += double(m_coefficients[t]) * m_model.delta(t, v);
        from.push_back(p);
        to.emplace_back(glm::vec3(lifted[i]));
    }
    if (from.size() < 6) return std::nullopt;
    return eval::align_rigid(from, to);
}

std::vector<glm::dvec3> FaceTracker::landmark_positions() const {
    std::vector<glm::dvec3> out;
    for (uint32_t v : m_model.landmarks.multi_pie_68) {
        glm::dvec3 p(m_model.neutral[v]);
        for (uint32_t t = 0; t < m_model.target_count(); ++t)
            if (m_coefficients[t] != 0.0f) p += double(m_coefficients[t]) * m_model.delta(t, v);
        out.push_back(p);
    }
    return out;
}

double FaceTracker::landmark_error_px(const landmarks::LandmarkPoints& points) const {
    const std::vector<glm::dvec3> vertices = landmark_positions();
    double sum = 0;
    size_t used = 0;
    for (size_t l = k_first_lifted; l < vertices.size() && l < points.size(); ++l) {
        const glm::dvec2 q = points[l];
        if (!std::isfinite(q.x) || !std::isfinite(q.y)) continue;
        const glm::dvec3 c(m_pose * glm::dvec4(vertices[l], 1.0));
        if (!(c.z > 0)) return INFINITY;
        sum += glm::length(glm::dvec2(m_depth.fx * c.x / c.z + m_depth.cx, m_depth.fy * c.y / c.z + m_depth.cy) - q);
        ++used;
    }
    return used ? sum / double(used) : INFINITY;
}

TrackedFace& FaceTracker::finish(TrackedFace& out, std::chrono::steady_clock::time_point wall_start) const {
    out.model_to_camera = m_pose;
    out.identity.assign(m_coefficients.begin(), m_coefficients.begin() + m_model.identity_count);
    out.expression.assign(m_coefficients.begin() + m_model.identity_count,
                          m_coefficients.begin() + m_model.identity_count + m_model.expression_count);
    out.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start).count();
    return out;
}

Result<TrackedFace> FaceTracker::track(const Image<uint16_t>& depth_mm,
                                       const std::optional<landmarks::LandmarkPoints>& points) {
    if (m_params.rgb_only) return track_rgb(nullptr, points);
    const auto wall_start = std::chrono::steady_clock::now();
    TrackedFace out;
    out.dense_count = uint32_t(m_dense.size());
    std::vector<glm::vec4> lifted;
    if (points) {
        lifted = lift_landmarks_by_depth(*points, depth_mm, m_depth, 2, double(m_params.depth.depth_scale));
        for (const glm::vec4& l : lifted) out.landmarks_lifted += l.w > 0 ? 1u : 0u;
    } else {
        lifted.assign(m_landmark_vertices.size(), glm::vec4(0.0f));
    }
    auto finish_lost = [&](std::string reason) {
        m_tracking = false;
        out.tracked = false;
        out.lost_reason = std::move(reason);
        return finish(out, wall_start);
    };

    const bool restart = !m_tracking;
    if (restart) {
        if (!points) return finish_lost("no face found by the landmark detector");
        const std::optional<glm::dmat4> start = rigid_start(lifted);
        if (!start)
            return finish_lost("only " + std::to_string(out.landmarks_lifted) + " landmarks have depth (6 are needed)");
        m_pose = *start;
        std::fill(m_coefficients.begin() + m_model.identity_count, m_coefficients.end(), 0.0f);
    }
    out.restarted = restart;
    const bool identity_free = m_identity_frames < m_params.identity_frames;

    graph::FrameGraph graph(&m_context, &m_pool);
    auto uploaded = depth::add_frame_upload(graph, m_depth, depth_mm, nullptr, false, "face tracking", "facetrack");
    if (!uploaded) return uploaded.error();
    const depth::DepthPyramid pyramid = depth::add_depth_preprocessing(graph, *uploaded, m_params.depth);
    const face::FaceModelBuffers model_buffers = m_model_gpu.import(graph);

    TrackProblem problem;
    problem.constraint_vertices = m_constraint_vertices->import(graph);
    problem.dense_count = uint32_t(m_dense.size());
    problem.landmark_count = uint32_t(m_landmark_vertices.size());
    problem.landmarks = lifted;
    problem.start_coefficients = m_coefficients;

    shader::FaceFitState initial{};
    initial.candidate_pose = glm::mat4(m_pose);
    initial.accepted_pose = initial.candidate_pose;
    facefit::SolveBuffers buffers = facefit::create_solve_buffers(
        graph, initial, m_coefficients, identity_free ? facefit::full_fit_layout() : facefit::tracker_fit_layout(m_model));
    const graph::BufferHandle constraints =
        add_face_tracking(graph, m_model, model_buffers, pyramid, problem, buffers,
                          restart ? m_params.start_stages : m_params.stages, m_params, identity_free);

    shader::FaceFitState state{};
    std::vector<shader::FitConstraint> final_constraints;
    gpu_run::read_into(graph, "readback.facetrack.constraints", constraints, final_constraints);
    graph.add_readback("readback.facetrack.state", buffers.state, [&state](const std::byte* data, size_t size) {
        if (size >= sizeof(state)) std::memcpy(&state, data, sizeof(state));
    });
    if (auto ok = graph.compile(); !ok) return ok.error();
    if (auto ok = graph.execute(); !ok) return ok.error();
    out.gpu_ms = graph.profile().total_ms();
    for (const char* prefix : {"depth.", "face.", "facetrack.correspondences", "facefit.jacobian",
                               "facefit.normal_equations", "facefit.gram_sum", "facefit.solve"})
        out.pass_ms.emplace_back(prefix, graph.profile().stage_ms(prefix));

    for (uint32_t i = 0; i < problem.dense_count && i < final_constraints.size(); ++i)
        out.dense_kept += final_constraints[i].target.w > 0 ? 1u : 0u;
    const glm::dmat4 pose(state.accepted_pose);
    bool finite = true;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) finite = finite && std::isfinite(pose[c][r]);
    for (float v : state.accepted) finite = finite && std::isfinite(v);
    if (!finite) return finish_lost("the solve diverged (non-finite parameters)");
    if (double(out.dense_kept) < double(m_params.min_kept_fraction) * double(problem.dense_count))
        return finish_lost("only " + std::to_string(out.dense_kept) + " of " + std::to_string(problem.dense_count) +
                           " face points found the depth frame");

    m_pose = pose;
    std::copy(state.accepted, state.accepted + HEADON_FACE_MAX_TARGETS, m_coefficients.begin());
    m_tracking = true;
    if (identity_free) ++m_identity_frames;
    out.tracked = true;
    out.energy = state.accepted_energy;
    return finish(out, wall_start);
}

Result<TrackedFace> FaceTracker::track(const Image<glm::u8vec3>& colour, const Image<uint16_t>& depth_mm,
                                       const std::optional<landmarks::LandmarkPoints>& points) {
    if (!m_params.rgb_only) return track(depth_mm, points);
    if (colour.width != m_depth.width || colour.height != m_depth.height)
        return make_error("face tracking: a colour frame of " + std::to_string(colour.width) + "x" + std::to_string(colour.height) +
                          ", the camera is " + std::to_string(m_depth.width) + "x" + std::to_string(m_depth.height));
    return track_rgb(&colour, points);
}

Result<TrackedFace> FaceTracker::track_rgb(const Image<glm::u8vec3>* colour,
                                           const std::optional<landmarks::LandmarkPoints>& points) {
    const auto wall_start = std::chrono::steady_clock::now();
    TrackedFace out;
    auto finish_lost = [&](std::string reason) {
        m_tracking = false;
        out.tracked = false;
        out.lost_reason = std::move(reason);
        return finish(out, wall_start);
    };
    if (!points) return finish_lost("no face found by the landmark detector");
    const bool restart = !m_tracking;
    if (restart) {
        // The current identity (the mean until it is estimated) with a neutral expression, placed by PnP.
        std::fill(m_coefficients.begin() + m_model.identity_count, m_coefficients.end(), 0.0f);
        const std::optional<LandmarkStart> start = landmark_pnp_start(landmark_positions(), *points, m_depth);
        if (!start) return finish_lost("PnP found no pose for the landmarks (fewer than 6, or behind the camera)");
        m_pose = start->model_to_camera;
    }
    out.restarted = restart;
    const bool identity_free = m_identity_frames < m_params.rgb_identity_frames;

    graph::FrameGraph graph(&m_context, &m_pool);
    const face::FaceModelBuffers model_buffers = m_model_gpu.import(graph);
    RgbTrackProblem problem;
    problem.constraint_vertices = m_constraint_vertices->import(graph);
    problem.landmarks = landmark_2d_records(*points, m_params);
    problem.start_coefficients = m_coefficients;
    // The photometric term: the albedo of the first frames, this frame's lighting at its start.
    const bool photometric_wanted =
        colour && std::any_of(m_params.rgb_stages.begin(), m_params.rgb_stages.end(),
                              [](const TrackStage& s) { return s.photometric_weight > 0; });
    std::optional<PhotometricFrame> frame;
    if (photometric_wanted) frame = photometric_frame(*colour);
    if (frame && !restart && m_photometric->has_albedo() &&
        landmark_error_px(*points) <= double(m_params.photometric_max_start_px)) {
        const PhotometricModel::View view = m_photometric->view(m_model, m_coefficients, m_pose, *frame, m_depth);
        problem.appearance = m_photometric->appearance(view, m_photometric->fit_lighting(view));
        problem.photometric_count = uint32_t(problem.appearance.size());
        problem.frame_records = &frame->records;
        for (const glm::vec4& a : problem.appearance) out.photometric_count += a.w > 0 ? 1u : 0u;
    }
    shader::FaceFitState initial{};
    initial.candidate_pose = glm::mat4(m_pose);
    initial.accepted_pose = initial.candidate_pose;
    facefit::SolveBuffers buffers = facefit::create_solve_buffers(
        graph, initial, m_coefficients, identity_free ? facefit::full_fit_layout() : facefit::tracker_fit_layout(m_model));
    add_face_tracking_rgb(graph, m_model, model_buffers, m_depth, problem, buffers,
                          restart ? m_params.rgb_start_stages : m_params.rgb_stages, m_params, identity_free);
    shader::FaceFitState state{};
    graph.add_readback("readback.facetrack.state", buffers.state, [&state](const std::byte* data, size_t size) {
        if (size >= sizeof(state)) std::memcpy(&state, data, sizeof(state));
    });
    if (auto ok = graph.compile(); !ok) return ok.error();
    if (auto ok = graph.execute(); !ok) return ok.error();
    out.gpu_ms = graph.profile().total_ms();
    for (const char* prefix : {"face.", "facetrack.landmarks_2d", "facetrack.photometric", "facefit.jacobian", "facefit.normal_equations",
                               "facefit.gram_sum", "facefit.solve"})
        out.pass_ms.emplace_back(prefix, graph.profile().stage_ms(prefix));

    const glm::dmat4 pose(state.accepted_pose);
    bool finite = true;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) finite = finite && std::isfinite(pose[c][r]);
    for (float v : state.accepted) finite = finite && std::isfinite(v);
    if (!finite) return finish_lost("the solve diverged (non-finite parameters)");
    const glm::dmat4 previous_pose = m_pose;
    const std::vector<float> previous = m_coefficients;
    m_pose = pose;
    std::copy(state.accepted, state.accepted + HEADON_FACE_MAX_TARGETS, m_coefficients.begin());
    // How far the model's fixed landmarks (17–67) stay from the detected ones.
    out.landmark_px = landmark_error_px(*points);
    if (!(out.landmark_px <= double(m_params.rgb_max_landmark_px))) {
        m_pose = previous_pose;  // keep the last good parameters
        m_coefficients = previous;
        return finish_lost("the model's landmarks stay " + std::to_string(out.landmark_px) +
                           " px from the detected ones on average (limit " +
                           std::to_string(m_params.rgb_max_landmark_px) + ")");
    }
    m_tracking = true;
    if (identity_free) ++m_identity_frames;
    // The albedo from the first tracked frames, at their solved geometry.
    if (frame && !m_photometric->albedo_fixed()) {
        const PhotometricModel::View view = m_photometric->view(m_model, m_coefficients, m_pose, *frame, m_depth);
        m_photometric->add_albedo_frame(view, m_photometric->fit_lighting(view));
    }
    out.tracked = true;
    out.energy = state.accepted_energy;
    return finish(out, wall_start);
}

}  // namespace headon::facetrack
