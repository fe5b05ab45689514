#include "compute/landmarks/landmark_eval.h"

#include <chrono>

#include <nlohmann/json.hpp>

#include "compute/landmarks/landmark_metrics.h"
#include "engine/util/statistics.h"

namespace headon::landmarks {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

ImageFit fit_face(LandmarkDetector& detector, const GreyImage& image, const std::optional<FaceBox>& labelled) {
    ImageFit fit;
    auto start = std::chrono::steady_clock::now();
    const std::vector<FaceDetection> faces = detector.detect_faces(image);
    fit.detect_ms = ms_since(start);
    fit.faces = int(faces.size());
    for (const FaceDetection& face : faces) {  // best score first
        if (!labelled) {
            fit.detection = face;
            break;
        }
        const glm::dvec2 c = face.box.center();
        const bool inside = c.x >= labelled->x0 && c.x < labelled->x1 && c.y >= labelled->y0 && c.y < labelled->y1;
        if (inside && (!fit.detection || box_iou(face.box, *labelled) > box_iou(fit.detection->box, *labelled)))
            fit.detection = face;
    }
    if (!fit.detection) return fit;
    start = std::chrono::steady_clock::now();
    fit.points = detector.fit(image, fit.detection->box);
    fit.fit_ms = ms_since(start);
    return fit;
}

Result<LandmarkPoints> landmarks_from_json(const nlohmann::json& value, const std::string& where) {
    if (!value.is_array() || value.size() != size_t(kLandmarkCount))
        return make_error(where + ": expected 68 [x, y] landmarks");
    LandmarkPoints points{};
    for (size_t i = 0; i < value.size(); ++i) {
        const auto& p = value[i];
        if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
            return make_error(where + ": landmark " + std::to_string(i) + " is not an [x, y] pair");
        points[i] = {p[0].get<double>(), p[1].get<double>()};
    }
    return points;
}

Result<SequenceEvaluation> evaluate_sequence(LandmarkDetector& detector, const io::Sequence& sequence,
                                             const SequenceEvalOptions& options) {
    const int count = int(sequence.frames.size());
    const int last = options.last < 0 ? count - 1 : options.last;
    if (options.first < 0 || last >= count || options.first > last)
        return make_error("sequence '" + sequence.dir.string() + "': frames " + std::to_string(options.first) + "…" +
                          std::to_string(last) + " outside 0…" + std::to_string(count - 1));
    if (sequence.groundtruth.empty())
        return make_error("sequence '" + sequence.dir.string() + "' has no ground truth (groundtruth/groundtruth.json)");
    LandmarkTracker tracker(detector, options.tracker);
    SequenceEvaluation eval;
    std::vector<double> nme_all, nme_inner, detected_ms, tracked_ms;
    for (int i = options.first; i <= last; ++i) {
        const std::string where = "'" + (sequence.dir / sequence.groundtruth_file).string() + "', frame " + std::to_string(i);
        const nlohmann::json& extra = io::frame_groundtruth(sequence, size_t(i)).extra;
        if (!extra.contains("landmarks_2d")) return make_error(where + ": no 'landmarks_2d'");
        auto truth = landmarks_from_json(extra["landmarks_2d"], where + ", 'landmarks_2d'");
        if (!truth) return truth.error();
        auto frame = io::read_frame(sequence, size_t(i), {.color = true, .depth = false});
        if (!frame) return frame.error();
        if (frame->color.empty()) return make_error("sequence '" + sequence.dir.string() + "' has no colour stream");

        const auto start = std::chrono::steady_clock::now();
        if (!options.track) tracker.reset();
        const std::optional<TrackedFace> face = tracker.next(to_grey(frame->color));
        FrameEvaluation f;
        f.ms = ms_since(start);
        f.frame = i;
        f.lost = tracker.last_lost();
        f.found = face.has_value();
        if (face) {
            f.source = face->source;
            f.points = face->points;
            auto all = nme(face->points, *truth);
            auto inner = nme(face->points, *truth, inner_points());
            if (!all) return make_error(where + ": " + all.error().reason);
            if (!inner) return make_error(where + ": " + inner.error().reason);
            f.nme_all = *all, f.nme_inner = *inner;
            f.px_all = mean_distance_px(face->points, *truth).value();
            f.px_inner = mean_distance_px(face->points, *truth, inner_points()).value();
            nme_all.push_back(f.nme_all), nme_inner.push_back(f.nme_inner);
            (face->source == FitSource::detected ? detected_ms : tracked_ms).push_back(f.ms);
        } else {
            ++eval.missed;
        }
        eval.frames.push_back(f);
    }
    eval.stats = tracker.stats();
    eval.mean_nme_all = mean(nme_all), eval.mean_nme_inner = mean(nme_inner);
    eval.median_detected_ms = median(detected_ms), eval.median_tracked_ms = median(tracked_ms);
    return eval;
}

}  // namespace headon::landmarks
