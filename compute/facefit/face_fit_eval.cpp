#include "compute/facefit/face_fit_eval.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "compute/eval/trajectory_metrics.h"
#include "compute/face/blendshape_reference.h"
#include "compute/landmarks/landmark_eval.h"
#include "engine/util/quoted.h"
#include "engine/util/statistics.h"

namespace headon::facefit {

Result<FaceFitTruth> load_face_fit_truth(const io::Sequence& sequence, size_t proxy_frame, size_t frontal_frame) {
    FaceFitTruth truth;
    const std::filesystem::path actor_path = sequence.dir / "groundtruth" / "actor.json";
    std::ifstream in(actor_path);
    if (!in) return make_error("ground truth: cannot read " + quoted(actor_path));
    nlohmann::json actor = nlohmann::json::parse(in, nullptr, false);
    if (actor.is_discarded() || !actor.contains("identity") || !actor["identity"].is_array())
        return make_error("ground truth: " + quoted(actor_path) + " has no 'identity' array");
    truth.identity = actor["identity"].get<std::vector<double>>();
    if (proxy_frame >= sequence.frames.size() || frontal_frame >= sequence.frames.size())
        return make_error("ground truth: frame outside the sequence");
    const io::FrameGroundTruth& first = io::frame_groundtruth(sequence, proxy_frame);
    if (!first.head_pose || !first.head_pose->head_to_camera)
        return make_error("ground truth: frame " + std::to_string(proxy_frame) + " has no head_pose.head_to_camera");
    truth.model_to_proxy = *first.head_pose->head_to_camera;
    if (first.extra.contains("expression")) truth.expression = first.extra["expression"].get<std::vector<double>>();
    const io::FrameGroundTruth& frontal = io::frame_groundtruth(sequence, frontal_frame);
    if (!frontal.extra.contains("landmarks_2d"))
        return make_error("ground truth: frame " + std::to_string(frontal_frame) + " has no landmarks_2d");
    auto points = landmarks::landmarks_from_json(frontal.extra["landmarks_2d"],
                                                 "frame " + std::to_string(frontal_frame) + " 'landmarks_2d'");
    if (!points) return points.error();
    truth.frontal_landmarks = *points;
    return truth;
}

landmarks::LandmarkPoints project_landmarks(const face::FaceModel& model, const std::vector<glm::dvec3>& posed,
                                            const Intrinsics& k, const glm::dmat4& camera_from_proxy) {
    landmarks::LandmarkPoints out{};
    for (size_t l = 0; l < out.size() && l < model.landmarks.multi_pie_68.size(); ++l) {
        const glm::dvec3 c = glm::dvec3(camera_from_proxy * glm::dvec4(posed[model.landmarks.multi_pie_68[l]], 1.0));
        out[l] = {k.fx * c.x / c.z + k.cx, k.fy * c.y / c.z + k.cy};
    }
    return out;
}

std::vector<std::pair<std::string, std::vector<uint32_t>>> face_error_regions(const face::FaceModel& model) {
    const std::vector<uint32_t>& landmarks = model.landmarks.multi_pie_68;
    const char* names[] = {"forehead", "brows", "eyes", "nose", "mouth", "jaw"};
    auto part_of_landmark = [](size_t l) { return l <= 16 ? 5 : l <= 26 ? 1 : l <= 35 ? 3 : l <= 47 ? 2 : 4; };
    double brow = 0;  // mean height of landmarks 17–26, model space (y down)
    for (size_t l = 17; l <= 26; ++l) brow += double(model.neutral[landmarks[l]].y) / 10.0;
    std::vector<std::pair<std::string, std::vector<uint32_t>>> parts;
    for (const char* n : names) parts.emplace_back(n, std::vector<uint32_t>{});
    const std::vector<uint32_t> narrow = model.region_vertices("narrow_face_area");
    for (uint32_t v : narrow) {
        const glm::vec3 p = model.neutral[v];
        int part = 0;
        if (!(p.y < brow - 0.01)) {
            float best = INFINITY;
            for (size_t l = 0; l < landmarks.size(); ++l)
                if (const float d = glm::length(model.neutral[landmarks[l]] - p); d < best) best = d, part = part_of_landmark(l);
        }
        parts[size_t(part)].second.push_back(v);
    }
    parts.emplace_back("all", narrow);
    return parts;
}

FaceFitErrors evaluate_face_fit(const face::FaceModel& model, const FaceFitResult& fit, const FaceFitTruth& truth,
                                const Intrinsics& intrinsics, const glm::dmat4& camera_from_proxy) {
    const std::vector<glm::dvec3> fitted = posed_model(model, fit.identity, fit.expression, fit.model_to_proxy);
    const std::vector<glm::dvec3> start = posed_model(model, {}, {}, fit.initial_model_to_proxy);
    const std::vector<glm::dvec3> actual = posed_model(model, truth.identity, truth.expression, truth.model_to_proxy);
    FaceFitErrors e;
    auto distances = [&](const std::vector<glm::dvec3>& a, const std::vector<uint32_t>& vertices) {
        std::vector<double> d;
        for (uint32_t v : vertices) d.push_back(1000.0 * glm::length(a[v] - actual[v]));
        return d;
    };
    const std::vector<double> narrow = distances(fitted, model.region_vertices("narrow_face_area"));
    e.face_mean_mm = mean(narrow);
    e.face_p95_mm = quantile(narrow, 0.95);
    e.face_max_mm = narrow.empty() ? 0.0 : *std::max_element(narrow.begin(), narrow.end());
    e.full_face_mean_mm = mean(distances(fitted, model.region_vertices("full_face_area")));
    {
        std::vector<glm::dvec3> from, to;
        for (uint32_t v : model.region_vertices("narrow_face_area")) from.push_back(fitted[v]), to.push_back(actual[v]);
        const glm::dmat4 align = eval::align_rigid(from, to);
        std::vector<double> d;
        for (size_t i = 0; i < from.size(); ++i) d.push_back(1000.0 * glm::length(glm::dvec3(align * glm::dvec4(from[i], 1.0)) - to[i]));
        e.shape_mean_mm = mean(d);
    }
    e.initial_face_mean_mm = mean(distances(start, model.region_vertices("narrow_face_area")));
    const std::vector<glm::dvec3> normals = face::reference::vertex_normals(model, actual);
    for (const auto& [name, vertices] : face_error_regions(model)) {
        FaceRegionError r{.name = name, .vertices = vertices.size()};
        for (uint32_t v : vertices) {
            const glm::dvec3 d = 1000.0 * (fitted[v] - actual[v]);
            const double along = glm::dot(d, normals[v]);
            r.mean_mm += glm::length(d);
            r.normal_mm += along;
            r.tangential_mm += glm::length(d - along * normals[v]);
        }
        const double n = std::max<double>(1.0, double(vertices.size()));
        r.mean_mm /= n, r.normal_mm /= n, r.tangential_mm /= n;
        e.regions.push_back(r);
    }
    const landmarks::LandmarkPoints projected = project_landmarks(model, fitted, intrinsics, camera_from_proxy);
    double all = 0, inner = 0;
    for (size_t l = 0; l < projected.size(); ++l) {
        const double d = glm::length(projected[l] - truth.frontal_landmarks[l]);
        all += d;
        if (l >= size_t(landmarks::kFirstInnerLandmark)) inner += d;
    }
    e.landmark_reproj_px = all / double(projected.size());
    e.landmark_reproj_inner_px = inner / double(projected.size() - landmarks::kFirstInnerLandmark);
    return e;
}

}  // namespace headon::facefit
