#include "compute/facetrack/track_conformance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/common/gpu_run.h"
#include "compute/face/blendshape_passes.h"
#include "compute/face/blendshape_reference.h"
#include "compute/face/face_conformance.h"
#include "compute/facefit/facefit_conformance.h"
#include "compute/facetrack/track_passes.h"
#include "compute/facetrack/track_reference.h"
#include "compute/facetrack/track_rgb_passes.h"

namespace headon::facetrack {

namespace {

using conformance::Check;
using graph::BufferHandle;

// The GPU poses the vertex in float (|p| ≈ 0.8 m) and back-projects the pixel's depth in float:
// ~1e-7 m per operation; 1 µm covers it.
constexpr double k_correspondence_tol_m = 1e-6;

// The 2-D landmark constraints: the ray's direction (unit, from float pixel arithmetic) and the
// weight fx·fy/z² · Cauchy, relative. Float: ~10 roundings of 6e-8 each in the weight, a few in
// the direction; 1e-5 leaves room and still catches a wrong formula (a dropped robust factor is
// ~1e-2 at the errors used, a focal length swapped for its mean ~1e-3 here).
constexpr double k_landmark_2d_tol = 1e-5;

// facetrack.landmarks_2d: the model at the seed's coefficients, posed 2° and 5 mm from the pose the
// detected landmarks come from (its projection plus ±3 px of seeded offsets), the jaw as contour
// records, one landmark unused; GPU against the double reference on the GPU's own positions.
Check check_landmarks_2d(gpu::Context& context, graph::TransientPool& pool, face::FaceModelGpu& gpu_model,
                         const face::FaceModel& model, const std::vector<double>& truth, const glm::dmat4& true_pose,
                         const Intrinsics& camera, uint32_t seed, const std::string& suffix) {
    const std::string name = "facetrack.landmarks_2d" + suffix;
    auto failed = [&](const std::string& reason) { return Check{name, INFINITY, INFINITY, 0, false, "", reason}; };
    const std::vector<glm::dvec3> true_positions = face::reference::evaluate(model, truth);
    landmarks::LandmarkPoints points{};
    uint32_t state = seed * 2654435761u + 12345u;
    auto offset = [&state]() {  // a seeded offset in [−3, 3] px
        state = state * 1664525u + 1013904223u;
        return 6.0 * double(state >> 8) / double(1u << 24) - 3.0;
    };
    for (size_t l = 0; l < points.size(); ++l) {
        const glm::dvec3 p(true_pose * glm::dvec4(true_positions[model.landmarks.multi_pie_68[l]], 1.0));
        points[l] = {camera.fx * p.x / p.z + camera.cx + offset(), camera.fy * p.y / p.z + camera.cy + offset()};
    }
    points[40] = {NAN, NAN};  // an undetected landmark: weight 0
    FaceTrackParams params;
    std::vector<shader::TrackLandmark2d> records = landmark_2d_records(points, params);
    for (auto& r : records) r.weight *= 2.0f;
    const std::vector<uint32_t> vertices = model.landmarks.multi_pie_68;
    const shader::TrackLandmark2dPush push = landmark_2d_push(camera, uint32_t(records.size()), 0, params);
    const glm::dmat4 start = glm::translate(true_pose, glm::dvec3(-0.004, 0.003, 0.003)) *
                             glm::rotate(glm::dmat4(1.0), glm::radians(2.0), glm::dvec3(0, 1, 0));
    const std::vector<float> coefficients = face::pack_coefficients(
        model, std::vector<float>(truth.begin(), truth.begin() + model.identity_count),
        std::vector<float>(truth.begin() + model.identity_count, truth.end()));
    std::vector<glm::vec4> positions;
    std::vector<shader::FitConstraint> constraints;
    {
        graph::FrameGraph g(&context, &pool);
        const face::FaceModelBuffers model_buffers = gpu_model.import(g);
        shader::FaceFitState fit_state{};
        fit_state.candidate_pose = fit_state.accepted_pose = glm::mat4(start);
        const BufferHandle state_buffer = g.upload_new_buffer("facetrack.state", &fit_state, sizeof(fit_state));
        const BufferHandle mesh = face::add_blendshapes(g, model_buffers, gpu_run::upload(g, "facetrack.coefficients", coefficients));
        const BufferHandle c = add_track_landmarks_2d(g, state_buffer, mesh, gpu_run::upload(g, "facetrack.vertices", vertices),
                                                      gpu_run::upload(g, "facetrack.landmarks_2d", records), push, "");
        gpu_run::read_into(g, "readback.facetrack.positions", mesh, positions);
        gpu_run::read_into(g, "readback.facetrack.constraints", c, constraints);
        if (auto ok = g.compile(); !ok) return failed("graph: " + ok.error().reason);
        if (auto ok = g.execute(); !ok) return failed("GPU run failed: " + ok.error().reason);
    }
    if (constraints.size() < records.size() || positions.size() != model.vertex_count()) return failed("readback size mismatch");
    std::vector<glm::dvec3> gpu_positions;
    for (const glm::vec4& p : positions) gpu_positions.emplace_back(p);
    std::vector<reference::Landmark2d> reference_landmarks;
    for (const auto& r : records)
        reference_landmarks.push_back({glm::dvec2(r.pixel), double(r.weight), r.contour > 0, glm::dvec2(r.tangent)});
    const auto cpu = reference::landmark_2d_constraints(glm::dmat4(glm::mat4(start)), gpu_positions, vertices, 0,
                                                         reference_landmarks, camera, push.robust_scale_px, push.min_depth_m);
    conformance::ErrorStats error;
    size_t used = 0, contours = 0;
    for (size_t i = 0; i < records.size(); ++i) {
        const shader::FitConstraint& g = constraints[i];
        const facefit::reference::Constraint& c = cpu[i];
        const double scale = std::max(std::abs(c.point_weight), std::abs(c.plane_weight));
        if (scale == 0) {  // unused: the GPU must write zero weights too
            error.add(std::abs(double(g.target.w)) + std::abs(double(g.normal.w)) > 0 ? INFINITY : 0.0);
            continue;
        }
        ++used;
        contours += reference_landmarks[i].contour ? 1u : 0u;
        const double e = std::max({glm::length(glm::dvec3(g.normal) - c.normal), glm::length(glm::dvec3(g.target)),
                                   std::abs(double(g.target.w) - c.point_weight) / scale,
                                   std::abs(double(g.normal.w) - c.plane_weight) / scale});
        error.add(e);
    }
    Check check = error.check(name, k_landmark_2d_tol, "relative",
                              std::to_string(used) + " of " + std::to_string(records.size()) + " landmarks used, " +
                                  std::to_string(contours) + " contour");
    if (used < 60 || contours < 15) {
        check.passed = false;
        check.detail += ": too few used landmarks for the check to mean anything";
    }
    return check;
}

// The photometric constraints: direction and weight relative, the residual r (intensity, recovered
// as |n|·n̂·(p − t)) absolute. Float: bilinear sums of ~0.5 intensities (~1e-7), the target's p − t
// at ~1 cm against |p| ≈ 0.8 m (~1e-5 relative of r/|n|); 1e-4 holds that and catches a dropped
// term (a missing −∂v/∂z component alone moves n by ~1e-1 here).
constexpr double k_photometric_tol = 1e-4;

// facetrack.photometric: the seeded model 2° and 5 mm from its true pose in a 320×240 frame of a
// smooth procedural colour pattern with analytic gradients; seeded per-vertex appearances (every
// 7th vertex invisible); written after the landmarks' constraints into the same buffer, as in
// tracking — the check also asks that those survive.
Check check_photometric(gpu::Context& context, graph::TransientPool& pool, face::FaceModelGpu& gpu_model,
                        const face::FaceModel& model, const std::vector<double>& truth, const glm::dmat4& true_pose,
                        const Intrinsics& camera, const std::string& suffix) {
    const std::string name = "facetrack.photometric" + suffix;
    auto failed = [&](const std::string& reason) { return Check{name, INFINITY, INFINITY, 0, false, "", reason}; };
    std::vector<glm::vec4> frame(size_t(camera.width) * size_t(camera.height) * 3);
    for (int y = 0; y < camera.height; ++y)
        for (int x = 0; x < camera.width; ++x) {
            const double u = x + 0.5, v = y + 0.5;
            const glm::dvec3 a(0.05, 0.07, 0.04), b(0.06, 0.03, 0.08);
            glm::dvec3 i(0.0), gx(0.0), gy(0.0);
            for (int c = 0; c < 3; ++c) {
                i[c] = 0.5 + 0.3 * std::sin(a[c] * u) * std::cos(b[c] * v);
                gx[c] = 0.3 * a[c] * std::cos(a[c] * u) * std::cos(b[c] * v);
                gy[c] = -0.3 * b[c] * std::sin(a[c] * u) * std::sin(b[c] * v);
            }
            const size_t k = (size_t(y) * size_t(camera.width) + size_t(x)) * 3;
            frame[k] = glm::vec4(glm::vec3(i), 0.0f);
            frame[k + 1] = glm::vec4(glm::vec3(gx), 0.0f);
            frame[k + 2] = glm::vec4(glm::vec3(gy), 0.0f);
        }
    FaceTrackParams params;
    std::vector<uint32_t> photometric;
    const std::vector<uint32_t> dense = track_dense_vertices(model, params);
    for (size_t i = 0; i < dense.size(); i += 3) photometric.push_back(dense[i]);
    std::vector<uint32_t> vertices = model.landmarks.multi_pie_68;
    for (uint32_t v : photometric) vertices.insert(vertices.end(), 3, v);
    std::vector<glm::vec4> appearance;
    uint32_t state = 7919u;
    auto unit = [&state]() {
        state = state * 1664525u + 1013904223u;
        return float(state >> 8) / float(1u << 24);
    };
    for (size_t i = 0; i < photometric.size(); ++i)
        appearance.emplace_back(0.2f + 0.6f * unit(), 0.2f + 0.6f * unit(), 0.2f + 0.6f * unit(), i % 7 == 3 ? 0.0f : 1.0f);
    // Landmarks at the true pose's projection (their constraints must survive the photometric pass).
    const std::vector<glm::dvec3> true_positions = face::reference::evaluate(model, truth);
    landmarks::LandmarkPoints points{};
    for (size_t l = 0; l < points.size(); ++l) {
        const glm::dvec3 p(true_pose * glm::dvec4(true_positions[model.landmarks.multi_pie_68[l]], 1.0));
        points[l] = {camera.fx * p.x / p.z + camera.cx + 1.0, camera.fy * p.y / p.z + camera.cy};
    }
    const std::vector<shader::TrackLandmark2d> records = landmark_2d_records(points, params);
    const uint32_t landmark_count = uint32_t(records.size()), total = landmark_count + 3 * uint32_t(photometric.size());
    const shader::TrackLandmark2dPush landmark_pc = landmark_2d_push(camera, landmark_count, 0, params);
    const shader::TrackPhotometricPush push =
        photometric_push(camera, uint32_t(photometric.size()), landmark_count, landmark_count, 30.0f, params);
    const glm::dmat4 start = glm::translate(true_pose, glm::dvec3(0.003, 0.004, -0.002)) *
                             glm::rotate(glm::dmat4(1.0), glm::radians(2.0), glm::dvec3(0, 0, 1));
    std::vector<float> coefficients = face::pack_coefficients(
        model, std::vector<float>(truth.begin(), truth.begin() + model.identity_count),
        std::vector<float>(truth.begin() + model.identity_count, truth.end()));
    std::vector<glm::vec4> positions;
    std::vector<shader::FitConstraint> constraints;
    {
        graph::FrameGraph g(&context, &pool);
        const face::FaceModelBuffers model_buffers = gpu_model.import(g);
        shader::FaceFitState fit_state{};
        fit_state.candidate_pose = fit_state.accepted_pose = glm::mat4(start);
        const BufferHandle state_buffer = g.upload_new_buffer("facetrack.state", &fit_state, sizeof(fit_state));
        const BufferHandle mesh = face::add_blendshapes(g, model_buffers, gpu_run::upload(g, "facetrack.coefficients", coefficients));
        const BufferHandle vertex_buffer = gpu_run::upload(g, "facetrack.vertices", vertices);
        BufferHandle c = add_track_landmarks_2d(g, state_buffer, mesh, vertex_buffer,
                                                gpu_run::upload(g, "facetrack.landmarks_2d", records), landmark_pc, "", total);
        c = add_track_photometric(g, state_buffer, mesh, vertex_buffer, gpu_run::upload(g, "facetrack.appearance", appearance),
                                  gpu_run::upload(g, "facetrack.frame", frame), c, push, "");
        gpu_run::read_into(g, "readback.facetrack.positions", mesh, positions);
        gpu_run::read_into(g, "readback.facetrack.constraints", c, constraints);
        if (auto ok = g.compile(); !ok) return failed("graph: " + ok.error().reason);
        if (auto ok = g.execute(); !ok) return failed("GPU run failed: " + ok.error().reason);
    }
    if (constraints.size() != total || positions.size() != model.vertex_count()) return failed("readback size mismatch");
    std::vector<glm::dvec3> gpu_positions;
    for (const glm::vec4& p : positions) gpu_positions.emplace_back(p);
    const std::vector<glm::dvec4> appearance_d(appearance.begin(), appearance.end());
    const glm::dmat4 pose_f{glm::mat4(start)};
    const auto cpu = reference::photometric_constraints(
        pose_f, gpu_positions, vertices, landmark_count, appearance_d, frame, camera,
        {.weight = push.weight, .robust_scale = push.robust_scale, .min_gradient = push.min_gradient});
    conformance::ErrorStats error;
    size_t used = 0, landmarks_kept = 0;
    for (uint32_t i = 0; i < landmark_count; ++i) landmarks_kept += constraints[i].target.w > 0 || constraints[i].normal.w > 0 ? 1u : 0u;
    for (size_t k = 0; k < cpu.size(); ++k) {
        const shader::FitConstraint& g = constraints[landmark_count + k];
        const facefit::reference::Constraint& c = cpu[k];
        if (c.plane_weight == 0) {
            error.add(g.normal.w != 0.0f || g.target.w != 0.0f ? INFINITY : 0.0);
            continue;
        }
        ++used;
        const glm::dvec3 p(pose_f * glm::dvec4(gpu_positions[vertices[landmark_count + k]], 1.0));
        // What the face fit's rows are made of: the direction √w n̂ (= √W n) and the residual
        // √w n̂·(p − t) (= √W r), both over √weight: relative, and intensity (× √(visibility · Cauchy)).
        const glm::dvec3 g_dir = std::sqrt(double(g.normal.w)) * glm::dvec3(g.normal);
        const glm::dvec3 c_dir = std::sqrt(c.plane_weight) * c.normal;
        const double g_res = glm::dot(g_dir, p - glm::dvec3(g.target)), c_res = glm::dot(c_dir, p - c.target);
        error.add(std::max(glm::length(g_dir - c_dir) / glm::length(c_dir), std::abs(g_res - c_res) / std::sqrt(double(push.weight))));
    }
    Check check = error.check(name, k_photometric_tol, "relative / intensity",
                              std::to_string(used) + " of " + std::to_string(cpu.size()) + " constraints kept, " +
                                  std::to_string(landmarks_kept) + " of 68 landmark constraints intact");
    if (used < cpu.size() / 2 || landmarks_kept < 60) {
        check.passed = false;
        check.detail += ": too few constraints (or the landmarks' were overwritten)";
    }
    return check;
}

}  // namespace

std::vector<Check> check_facetrack_kernels(gpu::Context& context, graph::TransientPool& pool,
                                           const face::FaceModel& model, uint32_t seed) {
    const std::string suffix = ".seed" + std::to_string(seed);
    std::vector<Check> checks;
    auto failed = [&](const std::string& reason) {
        checks.push_back({"facetrack.correspondences" + suffix, INFINITY, INFINITY, 0, false, "", reason});
        return checks;
    };
    auto gpu_model = face::FaceModelGpu::create(context, model);
    if (!gpu_model) return failed("model upload failed: " + gpu_model.error().reason);

    // The frame: the model at the seed's coefficients, splatted vertex by vertex (nearest wins).
    std::vector<double> truth = face::random_coefficients(model, seed);
    for (uint32_t j = model.identity_count; j < model.target_count(); ++j) truth[j] *= 0.3;
    const std::vector<glm::dvec3> true_positions = face::reference::evaluate(model, truth);
    const std::vector<glm::dvec3> true_normals = face::reference::vertex_normals(model, true_positions);
    const glm::dmat4 true_pose = glm::translate(glm::dmat4(1.0), glm::dvec3(0.01, -0.02, 0.8)) *
                                 glm::rotate(glm::dmat4(1.0), glm::radians(10.0), glm::normalize(glm::dvec3(0.2, 1, 0.1)));
    const Intrinsics camera{.fx = 285.15, .fy = 285.15, .cx = 160.0, .cy = 120.0, .width = 320, .height = 240};
    std::vector<glm::vec4> surface(size_t(camera.width) * size_t(camera.height), glm::vec4(0.0f));
    for (const char* region : {"face", "head_and_neck"})
        for (uint32_t v : model.region_vertices(region)) {
            const glm::dvec3 p(true_pose * glm::dvec4(true_positions[v], 1.0));
            const glm::dvec3 n = glm::normalize(glm::dmat3(true_pose) * true_normals[v]);
            if (glm::dot(n, p) >= 0) continue;  // a back face: the frame sees the front
            const int x = int(std::floor(camera.fx * p.x / p.z + camera.cx));
            const int y = int(std::floor(camera.fy * p.y / p.z + camera.cy));
            if (x < 0 || y < 0 || x >= camera.width || y >= camera.height) continue;
            glm::vec4& record = surface[size_t(y) * size_t(camera.width) + size_t(x)];
            if (record.x == 0.0f || p.z < record.x) record = glm::vec4(float(p.z), glm::vec3(n));
        }

    // The start: the true identity (the tracker's is fixed), no expression, 2° and 5 mm off.
    std::vector<float> identity;
    for (uint32_t t = 0; t < model.identity_count; ++t) identity.push_back(float(truth[t]));
    const std::vector<float> coefficients = face::pack_coefficients(model, identity, {});
    const glm::dmat4 start = glm::translate(true_pose, glm::dvec3(0.005, -0.003, 0.002)) *
                             glm::rotate(glm::dmat4(1.0), glm::radians(2.0), glm::dvec3(1, 0, 0));
    FaceTrackParams params;
    std::vector<uint32_t> vertices = track_dense_vertices(model, params);
    const uint32_t dense_count = uint32_t(vertices.size());
    std::vector<shader::FitConstraint> landmarks;
    for (size_t l = 17; l < model.landmarks.multi_pie_68.size(); ++l) {
        const uint32_t v = model.landmarks.multi_pie_68[l];
        vertices.push_back(v);
        landmarks.push_back({glm::vec4(glm::vec3(true_pose * glm::dvec4(true_positions[v], 1.0)), 1.0f), glm::vec4(0.0f)});
    }
    const TrackStage stage{.max_distance_m = 0.01f, .max_normal_angle_deg = 45, .robust_scale_m = 0.003f};
    depth::PyramidLevel level;
    level.intrinsics = camera;
    const shader::TrackCorrespondencePush push =
        correspondence_push(level, dense_count, uint32_t(landmarks.size()), stage, params);

    // The windowed blendshapes: base (targets before the window) + window, at the truth's coefficients.
    const facefit::FitLayout layout = facefit::tracker_fit_layout(model);
    std::vector<float> truth_f(truth.begin(), truth.end());
    const std::vector<float> all_coefficients = face::pack_coefficients(
        model, std::vector<float>(truth_f.begin(), truth_f.begin() + model.identity_count),
        std::vector<float>(truth_f.begin() + model.identity_count, truth_f.end()));
    std::vector<float> base_coefficients = all_coefficients;
    std::fill(base_coefficients.begin() + layout.first_target(), base_coefficients.end(), 0.0f);
    std::vector<glm::vec4> window_positions;

    std::vector<glm::vec4> positions, normals;
    std::vector<shader::FitConstraint> constraints;
    {
        graph::FrameGraph g(&context, &pool);
        const face::FaceModelBuffers model_buffers = gpu_model->import(g);
        shader::FaceFitState state{};
        state.candidate_pose = state.accepted_pose = glm::mat4(start);
        const BufferHandle state_buffer = g.upload_new_buffer("facetrack.state", &state, sizeof(state));
        const BufferHandle coefficient_buffer = gpu_run::upload(g, "facetrack.coefficients", coefficients);
        const face::FaceMesh mesh = face::add_face_evaluation(g, model_buffers, coefficient_buffer);
        const BufferHandle c = add_track_correspondences(
            g, state_buffer, mesh, gpu_run::upload(g, "facetrack.vertices", vertices),
            gpu_run::upload(g, "facetrack.surface", surface), gpu_run::upload(g, "facetrack.landmarks", landmarks), push, "");
        gpu_run::read_into(g, "readback.facetrack.positions", mesh.positions, positions);
        gpu_run::read_into(g, "readback.facetrack.normals", mesh.normals, normals);
        gpu_run::read_into(g, "readback.facetrack.constraints", c, constraints);
        const BufferHandle base = face::add_blendshapes(g, model_buffers, gpu_run::upload(g, "face.base", base_coefficients));
        const BufferHandle window = face::add_blendshapes_window(
            g, model_buffers, base, gpu_run::upload(g, "face.window_coefficients", all_coefficients), layout.first_group);
        gpu_run::read_into(g, "readback.face.window", window, window_positions);
        if (auto ok = g.compile(); !ok) return failed("graph: " + ok.error().reason);
        if (auto ok = g.execute(); !ok) return failed("GPU run failed: " + ok.error().reason);
    }
    if (constraints.size() != vertices.size() || positions.size() != model.vertex_count())
        return failed("readback size mismatch");

    std::vector<glm::dvec3> gpu_positions, gpu_normals;
    for (const glm::vec4& p : positions) gpu_positions.emplace_back(p);
    for (const glm::vec4& n : normals) gpu_normals.emplace_back(n);
    std::vector<glm::dvec4> surface_d(surface.begin(), surface.end());
    std::vector<facefit::reference::Constraint> landmark_d;
    for (const auto& l : landmarks) landmark_d.push_back({glm::dvec3(l.target), double(l.target.w), glm::dvec3(0.0), 0.0});
    const glm::dmat4 pose_f{glm::mat4(start)};
    const auto cpu = reference::projective_correspondences(
        pose_f, gpu_positions, gpu_normals, vertices, dense_count, landmark_d, surface_d, camera,
        {.max_distance_m = push.max_distance_m, .min_normal_cos = push.min_normal_cos, .min_facing_cos = push.min_facing_cos,
         .point_weight = push.point_weight, .plane_weight = push.plane_weight, .robust_scale_m = push.robust_scale_m});

    conformance::ErrorStats error;
    size_t kept = 0, borders = 0;
    for (uint32_t i = 0; i < vertices.size(); ++i) {
        const shader::FitConstraint& g = constraints[i];
        const facefit::reference::Constraint& c = cpu[i];
        const glm::dvec3 p(pose_f * glm::dvec4(gpu_positions[vertices[i]], 1.0));
        if (i >= dense_count) {  // landmarks: copied
            error.add(glm::length(glm::dvec3(g.target) - c.target) + std::abs(double(g.target.w) - c.point_weight));
            continue;
        }
        const bool g_kept = g.target.w > 0, c_kept = c.point_weight > 0;
        if (g_kept != c_kept) {
            const double u = camera.fx * p.x / p.z + camera.cx, w = camera.fy * p.y / p.z + camera.cy;
            const double border = std::min(std::abs(u - std::round(u)), std::abs(w - std::round(w)));
            if (border < 1e-3) {
                ++borders;
                continue;
            }
            error.add(INFINITY);
            continue;
        }
        if (!g_kept) continue;
        ++kept;
        error.add(glm::length(glm::dvec3(g.target) - p) - glm::length(c.target - p));
    }
    checks.push_back(error.check("facetrack.correspondences" + suffix, k_correspondence_tol_m, "m",
                                 std::to_string(kept) + " of " + std::to_string(dense_count) + " kept, " +
                                     std::to_string(borders) + " on a pixel border"));
    if (kept < dense_count / 4) {
        checks.back().passed = false;
        checks.back().detail += ": too few matches for the check to mean anything";
    }
    conformance::ErrorStats window_error;
    for (size_t v = 0; v < true_positions.size() && v < window_positions.size(); ++v)
        window_error.add(glm::length(glm::dvec3(window_positions[v]) - true_positions[v]));
    if (window_positions.size() != true_positions.size()) window_error.add(INFINITY);
    // Float sums of ~160 products of magnitude ≤ 1 cm, as face.blendshapes: 1 µm.
    checks.push_back(window_error.check("face.blendshapes_window" + suffix, 1e-6, "m",
                                        std::to_string(true_positions.size()) + " vertices, window from target " +
                                            std::to_string(layout.first_target())));
    checks.push_back(check_landmarks_2d(context, pool, *gpu_model, model, truth, true_pose, camera, seed, suffix));
    checks.push_back(check_photometric(context, pool, *gpu_model, model, truth, true_pose, camera, suffix));
    // The tracker's narrow Jacobian, normal equations and solve.
    const std::vector<Check> fit = facefit::check_facefit_kernels(context, pool, model, seed, facefit::tracker_fit_layout(model));
    checks.insert(checks.end(), fit.begin(), fit.end());
    return checks;
}

}  // namespace headon::facetrack
