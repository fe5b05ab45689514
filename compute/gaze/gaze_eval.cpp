#include "compute/gaze/gaze_eval.h"

#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>

#include "compute/landmarks/landmark_eval.h"
#include "compute/landmarks/landmark_tracker.h"
#include "engine/util/quoted.h"
#include "engine/util/statistics.h"

namespace headon::gaze {

namespace {

using nlohmann::json;

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

struct Truth {
    GazeAngles gaze;
    bool closed = false;
    std::optional<int> gaze_class;
    std::optional<glm::dmat4> head;
    std::optional<landmarks::LandmarkPoints> points;
    std::optional<std::array<glm::dvec2, 2>> pupils;
    std::array<double, 2> closure{0, 0};
};

Result<Truth> read_truth(const io::Sequence& seq, size_t f, const GazeEvalOptions& options) {
    const io::FrameGroundTruth& gt = io::frame_groundtruth(seq, f);
    const std::string where = quoted(seq.dir / seq.groundtruth_file) + ": frame " + std::to_string(f);
    Truth t;
    const auto g = gt.extra.find("gaze");
    if (g == gt.extra.end() || !g->is_object() || !g->contains("yaw_deg") || !g->contains("pitch_deg") ||
        !(*g)["yaw_deg"].is_number() || !(*g)["pitch_deg"].is_number())
        return make_error(where + " has no gaze.yaw_deg / gaze.pitch_deg");
    t.gaze = {(*g)["yaw_deg"].get<double>(), (*g)["pitch_deg"].get<double>()};
    t.closed = g->value("closed", false);
    if (g->contains("class") && (*g)["class"].is_number_integer()) t.gaze_class = (*g)["class"].get<int>();
    if (gt.head_pose && gt.head_pose->head_to_camera) t.head = *gt.head_pose->head_to_camera;
    else if (options.head_from_truth) return make_error(where + " has no head_pose.head_to_camera (use --head none)");
    if (const auto l = gt.extra.find("landmarks_2d"); l != gt.extra.end()) {
        auto points = landmarks::landmarks_from_json(*l, where + " landmarks_2d");
        if (!points) return points.error();
        t.points = *points;
    } else if (!options.detector) {
        return make_error(where + " has no landmarks_2d (use --landmarks dlib)");
    }
    if (const auto p = gt.extra.find("pupils_2d"); p != gt.extra.end() && p->is_array() && p->size() == 2) {
        std::array<glm::dvec2, 2> pupils;
        for (int e = 0; e < 2; ++e) {
            const json& q = (*p)[e];
            if (!q.is_array() || q.size() != 2 || !q[0].is_number() || !q[1].is_number())
                return make_error(where + ": pupils_2d[" + std::to_string(e) + "] is not an [x, y] pair");
            pupils[e] = {q[0].get<double>(), q[1].get<double>()};
        }
        t.pupils = pupils;
    }
    if (const auto c = gt.extra.find("eye_closure"); c != gt.extra.end() && c->is_array() && c->size() == 2 &&
                                                      (*c)[0].is_number() && (*c)[1].is_number())
        t.closure = {(*c)[0].get<double>(), (*c)[1].get<double>()};
    return t;
}

}  // namespace

Result<GazeEvaluation> evaluate_gaze(gpu::Context& context, const io::Sequence& sequence, const GazeEvalOptions& options) {
    if (!sequence.info.color) return make_error("sequence " + quoted(sequence.dir) + " has no colour stream");
    const io::ColorStream& stream = *sequence.info.color;
    const Intrinsics camera = stream.calibration ? stream.calibration->pinhole : Intrinsics{};
    auto estimator = GazeEstimator::create(context, stream.width, stream.height, options.params);
    if (!estimator) return estimator.error();
    if (options.classes) (*estimator)->set_classes(*options.classes);
    std::optional<landmarks::LandmarkTracker> tracker;
    if (options.detector) tracker.emplace(*options.detector);

    GazeEvaluation out;
    out.has_truth = sequence.groundtruth.size() == sequence.frames.size() && !sequence.frames.empty();
    if (!out.has_truth && !options.detector)
        return make_error("sequence " + quoted(sequence.dir) + " has no ground truth: its landmarks must come from dlib (--landmarks dlib)");
    std::vector<Truth> truths;
    double total_ms = 0, gpu_ms = 0, landmark_ms = 0;
    std::vector<double> frame_ms;
    int estimated = 0;
    for (size_t f = 0; f < sequence.frames.size(); ++f) {
        auto frame = io::read_frame(sequence, f, {.color = true, .depth = false});
        if (!frame) return frame.error();
        GazeFrame record;
        record.frame = int(f);
        Truth truth;
        if (out.has_truth) {
            auto t = read_truth(sequence, f, options);
            if (!t) return t.error();
            truth = *t;
            record.has_truth = true, record.truth = truth.gaze, record.truth_closed = truth.closed, record.truth_class = truth.gaze_class;
        }
        std::optional<landmarks::LandmarkPoints> points = truth.points;
        if (tracker) {
            const auto start = std::chrono::steady_clock::now();
            const auto face = tracker->next(landmarks::to_grey(frame->color));
            landmark_ms += ms_since(start);
            points = face ? std::optional(face->points) : std::nullopt;
        }
        if (points) {
            record.face = true, record.points = *points;
            const auto start = std::chrono::steady_clock::now();
            auto estimate = (*estimator)->estimate(frame->color, *points, options.head_from_truth ? truth.head : std::nullopt, camera);
            if (!estimate) return make_error("frame " + std::to_string(f) + ": " + estimate.error().reason);
            frame_ms.push_back(ms_since(start));
            total_ms += frame_ms.back(), gpu_ms += (*estimator)->last_gpu_ms(), ++estimated;
            record.estimate = *estimate;
        } else {
            ++out.no_face;
            (*estimator)->reset();
        }
        out.frames.push_back(record);
        truths.push_back(truth);
    }
    out.ms_per_frame = estimated ? total_ms / estimated : 0;
    out.ms_per_frame_median = median(frame_ms);
    out.gpu_ms_per_frame = estimated ? gpu_ms / estimated : 0;
    out.landmark_ms_per_frame = tracker && !out.frames.empty() ? landmark_ms / double(out.frames.size()) : 0;
    if (!out.has_truth) return out;

    const double fps = sequence.frames.size() > 1
                           ? 1e6 * double(sequence.frames.size() - 1) /
                                 double(sequence.frames.back().timestamp_us - sequence.frames.front().timestamp_us)
                           : 30.0;
    const double max_step = options.fixation_deg_per_s / fps;
    std::vector<double> errors, yaw_errors, pitch_errors, pupil_errors;
    std::vector<bool> found_closed, truth_closed;
    int class_scored = 0, class_correct = 0;
    for (size_t i = 0; i < out.frames.size(); ++i) {
        GazeFrame& r = out.frames[i];
        const bool still_before = i == 0 || angle_between_deg(r.truth, out.frames[i - 1].truth) < max_step;
        const bool still_after = i + 1 == out.frames.size() || angle_between_deg(r.truth, out.frames[i + 1].truth) < max_step;
        r.fixation = still_before && still_after;
        if (!r.face) continue;
        found_closed.push_back(r.estimate.closed), truth_closed.push_back(r.truth_closed);
        if (options.classes && r.truth_class && !r.truth_closed) {
            ++class_scored;
            class_correct += r.estimate.gaze_class == *r.truth_class;
        }
        for (int e = 0; e < 2; ++e)
            if (truths[i].pupils && truths[i].closure[e] < 0.5 && r.estimate.score[e] >= options.params.min_score) {
                r.pupil_px[e] = glm::length(r.estimate.pupil_px[e] - (*truths[i].pupils)[e]);
                pupil_errors.push_back(r.pupil_px[e]);
            }
        if (r.truth_closed || !r.fixation) continue;
        if (!r.estimate.valid) {
            ++out.no_pupil;
            continue;
        }
        const GazeAngles est{r.estimate.yaw_deg, r.estimate.pitch_deg};
        r.error_deg = angle_between_deg(est, r.truth);
        errors.push_back(r.error_deg);
        yaw_errors.push_back(std::abs(est.yaw_deg - r.truth.yaw_deg));
        pitch_errors.push_back(std::abs(est.pitch_deg - r.truth.pitch_deg));
    }
    out.scored = int(errors.size());
    out.gaze_median_deg = median(errors), out.gaze_mean_deg = mean(errors);
    out.gaze_yaw_median_deg = median(yaw_errors), out.gaze_pitch_median_deg = median(pitch_errors);
    out.blinks = score_binary(found_closed, truth_closed);
    out.blink_f1 = out.blinks.f1();
    out.pupil_px_mean = mean(pupil_errors);
    if (class_scored) out.class_accuracy = double(class_correct) / class_scored;
    return out;
}

json gaze_evaluation_json(const GazeEvaluation& e, bool per_frame) {
    json j = {{"frames", e.frames.size()},
              {"no_face_frames", e.no_face},
              {"ms_per_frame", e.ms_per_frame},
              {"ms_per_frame_median", e.ms_per_frame_median},
              {"gpu_ms_per_frame", e.gpu_ms_per_frame},
              {"landmark_ms_per_frame", e.landmark_ms_per_frame}};
    if (e.has_truth) {
        j["gaze_median_deg"] = e.gaze_median_deg, j["gaze_mean_deg"] = e.gaze_mean_deg;
        j["gaze_yaw_median_deg"] = e.gaze_yaw_median_deg, j["gaze_pitch_median_deg"] = e.gaze_pitch_median_deg;
        j["gaze_scored_frames"] = e.scored, j["no_pupil_frames"] = e.no_pupil;
        j["blink_f1"] = e.blink_f1;
        j["blink_true_positive"] = e.blinks.true_positive, j["blink_false_positive"] = e.blinks.false_positive;
        j["blink_false_negative"] = e.blinks.false_negative;
        j["pupil_px_mean"] = e.pupil_px_mean;
        if (e.class_accuracy) j["gaze_class_accuracy"] = *e.class_accuracy;
    }
    if (per_frame) {
        json frames = json::array();
        for (const GazeFrame& f : e.frames) {
            json r = {{"frame", f.frame}, {"face", f.face}};
            if (f.face)
                r.update({{"yaw_deg", f.estimate.yaw_deg}, {"pitch_deg", f.estimate.pitch_deg}, {"valid", f.estimate.valid},
                          {"closure", {f.estimate.closure[0], f.estimate.closure[1]}}, {"closed", f.estimate.closed},
                          {"darkness", {std::isfinite(f.estimate.darkness[0]) ? f.estimate.darkness[0] : -1.0,
                                        std::isfinite(f.estimate.darkness[1]) ? f.estimate.darkness[1] : -1.0}},
                          {"pupils_2d", {{f.estimate.pupil_px[0].x, f.estimate.pupil_px[0].y}, {f.estimate.pupil_px[1].x, f.estimate.pupil_px[1].y}}},
                          {"score", {f.estimate.score[0], f.estimate.score[1]}}, {"gaze_class", f.estimate.gaze_class}});
            if (f.has_truth) r.update({{"truth_yaw_deg", f.truth.yaw_deg}, {"truth_pitch_deg", f.truth.pitch_deg},
                                       {"truth_closed", f.truth_closed}, {"fixation", f.fixation}, {"error_deg", f.error_deg}});
            frames.push_back(r);
        }
        j["per_frame"] = frames;
    }
    return j;
}

}  // namespace headon::gaze
