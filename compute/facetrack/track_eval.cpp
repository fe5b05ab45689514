#include "compute/facetrack/track_eval.h"

#include <algorithm>
#include <cmath>

#include "compute/gaze/blink.h"
#include "compute/landmarks/landmark_eval.h"
#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"
#include "engine/util/statistics.h"

namespace headon::facetrack {

namespace {

double rotation_angle_deg(const glm::dmat3& a, const glm::dmat3& b) {
    const glm::dmat3 d = a * glm::transpose(b);
    const double c = std::clamp((d[0][0] + d[1][1] + d[2][2] - 1.0) / 2.0, -1.0, 1.0);
    return std::acos(c) * 180.0 / M_PI;
}

}  // namespace

Result<std::vector<FaceTruth>> read_face_truth(const io::Sequence& sequence, size_t expression_count) {
    if (sequence.groundtruth.size() != sequence.frames.size() || sequence.frames.empty())
        return make_error("sequence " + quoted(sequence.dir) + " has no ground truth (groundtruth/groundtruth.json)");
    std::vector<FaceTruth> out;
    for (size_t f = 0; f < sequence.frames.size(); ++f) {
        const io::FrameGroundTruth& gt = sequence.groundtruth[f];
        const std::string where = "sequence " + quoted(sequence.dir) + ": frame " + std::to_string(f);
        FaceTruth t;
        if (!gt.head_pose || !gt.head_pose->head_to_camera) return make_error(where + ": no 'head_pose.head_to_camera'");
        if (gt.head_pose->camera != "depth") return make_error(where + ": 'head_pose' is not in the depth camera");
        t.head_to_camera = *gt.head_pose->head_to_camera;
        t.timestamp_us = sequence.frames[f].timestamp_us;
        if (const auto torso = gt.extra.find("torso_pose"); torso != gt.extra.end() && torso->is_object()) {
            auto m = io::parse_rigid_rows(torso->value("torso_to_camera", nlohmann::json()),
                                          sequence.dir / sequence.groundtruth_file,
                                          "frames[" + std::to_string(f) + "].torso_pose.torso_to_camera");
            if (!m) return m.error();
            t.torso_to_camera = *m;
        }
        if (const auto g = gt.extra.find("gaze"); g != gt.extra.end() && g->is_object()) {
            if (g->contains("yaw_deg") && g->contains("pitch_deg") && (*g)["yaw_deg"].is_number() && (*g)["pitch_deg"].is_number())
                t.gaze = gaze::GazeAngles{(*g)["yaw_deg"].get<double>(), (*g)["pitch_deg"].get<double>()};
            t.eyes_closed = g->value("closed", false);
        }
        const auto e = gt.extra.find("expression");
        if (e == gt.extra.end() || !e->is_array() || e->size() != expression_count)
            return make_error(where + ": no 'expression' of " + std::to_string(expression_count) + " weights");
        for (const auto& w : *e) {
            if (!w.is_number()) return make_error(where + ": 'expression' holds " + w.dump());
            t.expression.push_back(w.get<double>());
        }
        const auto l = gt.extra.find("landmarks_2d");
        if (l == gt.extra.end()) return make_error(where + ": no 'landmarks_2d'");
        auto points = landmarks::landmarks_from_json(*l, where + ", 'landmarks_2d'");
        if (!points) return points.error();
        t.landmarks_2d = *points;
        // Without the visibility flags every landmark counts.
        const auto v = gt.extra.find("landmarks_visible");
        const bool flags = v != gt.extra.end() && v->is_array() && v->size() == t.landmark_visible.size();
        for (size_t k = 0; k < t.landmark_visible.size(); ++k)
            t.landmark_visible[k] = !flags || !(*v)[k].is_boolean() || (*v)[k].get<bool>();
        out.push_back(std::move(t));
    }
    return out;
}

landmarks::LandmarkPoints project_model_landmarks(const face::FaceModel& model, const TrackedFace& face,
                                                  const Intrinsics& camera) {
    landmarks::LandmarkPoints out{};
    for (size_t l = 0; l < out.size() && l < model.landmarks.multi_pie_68.size(); ++l) {
        const uint32_t v = model.landmarks.multi_pie_68[l];
        glm::dvec3 p(model.neutral[v]);
        for (size_t t = 0; t < face.identity.size(); ++t)
            if (face.identity[t] != 0) p += face.identity[t] * model.delta(uint32_t(t), v);
        for (size_t t = 0; t < face.expression.size(); ++t)
            if (face.expression[t] != 0) p += face.expression[t] * model.delta(model.identity_count + uint32_t(t), v);
        const glm::dvec3 c(face.model_to_camera * glm::dvec4(p, 1.0));
        out[l] = {camera.fx * c.x / c.z + camera.cx, camera.fy * c.y / c.z + camera.cy};
    }
    return out;
}

FaceTrackEvaluation evaluate_face_tracking(const face::FaceModel& model, const Intrinsics& camera,
                                           const std::vector<FaceTruth>& truth, const std::vector<TrackedFace>& tracked) {
    FaceTrackEvaluation e;
    std::vector<double> rotations, translations;
    double expression_sum = 0, landmark_sum = 0, active_sum = 0, inactive_sum = 0;
    size_t landmark_count = 0, active_count = 0, inactive_count = 0, tracked_count = 0;
    for (size_t f = 0; f < truth.size() && f < tracked.size(); ++f) {
        FaceFrameError fe;
        const TrackedFace& face = tracked[f];
        const FaceTruth& t = truth[f];
        fe.tracked = face.tracked;
        if (!face.tracked) {
            ++e.lost_frames;
            e.frames.push_back(fe);
            continue;
        }
        ++tracked_count;
        fe.rotation_deg = rotation_angle_deg(glm::dmat3(face.model_to_camera), glm::dmat3(t.head_to_camera));
        fe.translation_mm = 1000.0 * glm::length(glm::dvec3(face.model_to_camera[3] - t.head_to_camera[3]));
        double sum = 0;
        for (size_t k = 0; k < t.expression.size(); ++k) {
            const double d = std::abs((k < face.expression.size() ? face.expression[k] : 0.0) - t.expression[k]);
            sum += d;
            if (t.expression[k] > 0.05) active_sum += d, ++active_count;
            else inactive_sum += d, ++inactive_count;
        }
        fe.expression_mae = t.expression.empty() ? 0.0 : sum / double(t.expression.size());
        const landmarks::LandmarkPoints projected = project_model_landmarks(model, face, camera);
        double lsum = 0;
        size_t lcount = 0;
        for (size_t l = 0; l < projected.size(); ++l) {
            if (!t.landmark_visible[l]) continue;
            lsum += glm::length(projected[l] - t.landmarks_2d[l]);
            ++lcount;
        }
        fe.landmark_px = lcount ? lsum / double(lcount) : 0.0;
        landmark_sum += lsum;
        landmark_count += lcount;
        expression_sum += fe.expression_mae;
        rotations.push_back(fe.rotation_deg);
        translations.push_back(fe.translation_mm);
        e.head_rot_max_deg = std::max(e.head_rot_max_deg, fe.rotation_deg);
        e.head_trans_max_mm = std::max(e.head_trans_max_mm, fe.translation_mm);
        e.frames.push_back(fe);
    }
    if (tracked_count) {
        e.head_rot_median_deg = median(rotations);
        e.head_trans_median_mm = median(translations);
        e.expr_mae = expression_sum / double(tracked_count);
    }
    e.landmark_px_mean = landmark_count ? landmark_sum / double(landmark_count) : 0.0;
    e.expr_mae_active = active_count ? active_sum / double(active_count) : 0.0;
    e.expr_mae_inactive = inactive_count ? inactive_sum / double(inactive_count) : 0.0;
    return e;
}

SourceTrackEvaluation evaluate_source_tracking(const face::FaceModel& model, const Intrinsics& camera,
                                               const std::vector<FaceTruth>& truth, const std::vector<SourceFrame>& frames) {
    SourceTrackEvaluation e;
    std::vector<TrackedFace> faces;
    for (const SourceFrame& f : frames) faces.push_back(f.face);
    e.face = evaluate_face_tracking(model, camera, truth, faces);
    const size_t n = std::min(truth.size(), frames.size());

    std::optional<size_t> first;
    std::vector<double> torso_errors;
    for (size_t k = 0; k < n; ++k) {
        if (!frames[k].torso || frames[k].torso->lost || !truth[k].torso_to_camera) continue;
        if (!first) first = k;
        const glm::dmat3 tracked = glm::dmat3(frames[k].torso->camera_from_rest) *
                                   glm::transpose(glm::dmat3(frames[*first].torso->camera_from_rest));
        const glm::dmat3 real = glm::dmat3(*truth[k].torso_to_camera) * glm::transpose(glm::dmat3(*truth[*first].torso_to_camera));
        torso_errors.push_back(rotation_angle_deg(tracked, real));
    }
    e.torso_frames = torso_errors.size();
    if (!torso_errors.empty()) {
        e.torso_rot_median_deg = median(torso_errors);
        e.torso_rot_max_deg = *std::max_element(torso_errors.begin(), torso_errors.end());
    }

    // A fixation: the true gaze moves under 30°/s to both neighbouring frames.
    auto speed = [&](size_t a, size_t b) {
        const double dt = double(truth[b].timestamp_us - truth[a].timestamp_us) * 1e-6;
        if (!truth[a].gaze || !truth[b].gaze || !(dt > 0)) return double(INFINITY);
        return gaze::angle_between_deg(*truth[a].gaze, *truth[b].gaze) / dt;
    };
    std::vector<double> gaze_errors;
    std::vector<bool> found, closed;
    for (size_t k = 0; k < n; ++k) {
        if (!frames[k].gaze) continue;
        found.push_back(frames[k].gaze->closed);
        closed.push_back(truth[k].eyes_closed);
        const bool fixation = truth[k].gaze && (k == 0 || speed(k - 1, k) < 30.0) && (k + 1 >= n || speed(k, k + 1) < 30.0);
        if (!fixation || truth[k].eyes_closed || !frames[k].gaze->valid) continue;
        gaze_errors.push_back(gaze::angle_between_deg({frames[k].gaze->yaw_deg, frames[k].gaze->pitch_deg}, *truth[k].gaze));
    }
    e.gaze_scored = gaze_errors.size();
    if (!gaze_errors.empty()) e.gaze_median_deg = median(gaze_errors);
    const gaze::BinaryScore blinks = gaze::score_binary(found, closed);
    e.blink_f1 = blinks.f1();
    e.blink_true_positive = blinks.true_positive;
    e.blink_false_positive = blinks.false_positive;
    e.blink_false_negative = blinks.false_negative;
    return e;
}

DetectorAgreement evaluate_against_detector(const face::FaceModel& model, const Intrinsics& camera,
                                            const std::vector<std::optional<landmarks::LandmarkPoints>>& detected,
                                            const std::vector<TrackedFace>& tracked, double still_px) {
    DetectorAgreement a;
    double sum = 0, sum_fixed = 0, jitter = 0, detector_jitter = 0;
    size_t count = 0, count_fixed = 0;
    std::optional<landmarks::LandmarkPoints> previous_model, previous_detected;
    for (size_t f = 0; f < detected.size() && f < tracked.size(); ++f) {
        if (!detected[f] || !tracked[f].tracked) {
            previous_model.reset();
            previous_detected.reset();
            continue;
        }
        const landmarks::LandmarkPoints projected = project_model_landmarks(model, tracked[f], camera);
        const landmarks::LandmarkPoints& d = *detected[f];
        ++a.frames;
        for (size_t l = 0; l < d.size(); ++l) {
            const double e = glm::length(projected[l] - d[l]);
            if (!std::isfinite(e)) continue;
            sum += e;
            ++count;
            if (l >= 17) {
                sum_fixed += e;
                ++count_fixed;
            }
        }
        if (previous_model && previous_detected) {
            std::vector<double> moved;
            for (size_t l = 17; l < d.size(); ++l) moved.push_back(glm::length(d[l] - (*previous_detected)[l]));
            std::nth_element(moved.begin(), moved.begin() + long(moved.size() / 2), moved.end());
            if (!moved.empty() && moved[moved.size() / 2] <= still_px) {
                double m = 0, dm = 0;
                for (size_t l = 0; l < d.size(); ++l) {
                    m += glm::length(projected[l] - (*previous_model)[l]);
                    dm += glm::length(d[l] - (*previous_detected)[l]);
                }
                jitter += m / double(d.size());
                detector_jitter += dm / double(d.size());
                ++a.still_frames;
            }
        }
        previous_model = projected;
        previous_detected = d;
    }
    a.landmark_px_mean = count ? sum / double(count) : 0;
    a.landmark_px_mean_fixed = count_fixed ? sum_fixed / double(count_fixed) : 0;
    a.jitter_px = a.still_frames ? jitter / double(a.still_frames) : 0;
    a.detector_jitter_px = a.still_frames ? detector_jitter / double(a.still_frames) : 0;
    return a;
}

}  // namespace headon::facetrack
