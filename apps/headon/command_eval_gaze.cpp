// `headon eval gaze --sequence SEQDIR [--landmarks truth|dlib] [--head truth|none] [--rig RIGDIR]
// [--json FILE] [--overlay PNG]`: compute/gaze over a sequence, against the studio's truth when it
// has one (gaze_eval.h says which frames are scored).
#include <algorithm>
#include <cstdio>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/picture_file.h"
#include "compute/gaze/gaze_eval.h"
#include "compute/landmarks/dlib_landmarks.h"
#include "engine/io/atomic_file.h"
#include "engine/io/image_mat.h"
#include "engine/io/rig_bundle.h"
#include "engine/util/quoted.h"

namespace headon::cli {

namespace {

void print_help() {
    std::puts(
        "usage: headon eval gaze --sequence SEQDIR [--landmarks truth|dlib] [--head truth|none] [--rig RIGDIR]\n"
        "                        [--json FILE] [--overlay PNG]\n"
        "  pupils found on the GPU inside the landmarks' eye regions, gaze (yaw, pitch relative to the head) and\n"
        "  blinks from the lid distance, against a synthetic sequence's ground truth (without one: what was found)\n"
        "  --landmarks truth|dlib  the truth's landmarks_2d (default: gaze error alone) or dlib's tracker (the real path)\n"
        "  --head truth|none       the head rotation from the truth (default; stands in for the face tracker) or a frontal head\n"
        "  --rig RIGDIR            also map the gaze to the rig's classes (eyes/eyes.json); scored where the truth has classes\n"
        "  --json FILE             gaze_median_deg, gaze_yaw_median_deg, gaze_pitch_median_deg, blink_f1, pupil_px_mean,\n"
        "                          ms_per_frame (the gaze stage: upload, GPU search, readback, geometry), per frame\n"
        "  --overlay PNG           eye crops of 8 frames with the pupils found (red) and true (green)\n"
        "  --device D --validation");
}

int fail(const std::string& reason) {
    std::fprintf(stderr, "headon eval gaze: %s\n", reason.c_str());
    return 1;
}

Result<void> write_overlay(const std::filesystem::path& path, const io::Sequence& sequence, const gaze::GazeEvaluation& evaluation) {
    std::vector<const gaze::GazeFrame*> frames;
    for (const gaze::GazeFrame& f : evaluation.frames)
        if (f.face) frames.push_back(&f);
    if (frames.empty()) return make_error("--overlay: no frame had a face");
    const size_t count = std::min<size_t>(8, frames.size());
    constexpr int scale = 4, crop_w = 120, crop_h = 40;
    std::vector<cv::Mat> rows;
    for (size_t k = 0; k < count; ++k) {
        const gaze::GazeFrame& f = *frames[k * frames.size() / count];
        auto colour = io::read_frame(sequence, size_t(f.frame), {.color = true, .depth = false});
        if (!colour) return colour.error();
        const cv::Mat rgb = io::mat_view(colour->color);
        glm::dvec2 centre(0);
        for (int i = 36; i < 48; ++i) centre += f.points[i] / 12.0;
        const double eye_span = glm::length(f.points[45] - f.points[36]);
        const double zoom = std::clamp(0.8 * crop_w / std::max(eye_span, 1.0), 0.5, 8.0);
        const cv::Matx23d warp(zoom * scale, 0, scale * crop_w / 2.0 - zoom * scale * centre.x, 0, zoom * scale,
                               scale * crop_h / 2.0 - zoom * scale * centre.y);
        cv::Mat crop;
        cv::warpAffine(rgb, crop, warp, {scale * crop_w, scale * crop_h}, cv::INTER_NEAREST);
        auto to_crop = [&](glm::dvec2 p) { return cv::Point2d(warp(0, 0) * p.x + warp(0, 2), warp(1, 1) * p.y + warp(1, 2)); };
        for (int i = 36; i < 48; ++i) cv::circle(crop, to_crop(f.points[i]), 3, {255, 255, 0}, -1);
        for (int e = 0; e < 2; ++e)
            if (f.estimate.score[e] > 0) cv::drawMarker(crop, to_crop(f.estimate.pupil_px[e]), {255, 0, 0}, cv::MARKER_CROSS, 24, 2);
        if (f.has_truth) {
            const auto& gt = io::frame_groundtruth(sequence, size_t(f.frame)).extra;
            if (gt.contains("pupils_2d"))
                for (int e = 0; e < 2; ++e)
                    cv::drawMarker(crop, to_crop({gt["pupils_2d"][e][0].get<double>(), gt["pupils_2d"][e][1].get<double>()}),
                                   {0, 255, 0}, cv::MARKER_TILTED_CROSS, 16, 2);
        }
        char label[128];
        std::snprintf(label, sizeof label, "frame %d  yaw %.1f pitch %.1f%s", f.frame, f.estimate.yaw_deg, f.estimate.pitch_deg,
                      f.estimate.closed ? "  closed" : "");
        cv::putText(crop, label, {6, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 2);
        rows.push_back(crop);
    }
    cv::Mat picture, bgr;
    cv::vconcat(rows, picture);
    cv::cvtColor(picture, bgr, cv::COLOR_RGB2BGR);
    return write_picture_png(path, bgr);
}

}  // namespace

int run_eval_gaze(Args& args) {
    if (args.flag("--help")) {
        print_help();
        return 0;
    }
    const auto sequence_dir = args.value("--sequence");
    const std::string landmarks = args.value("--landmarks").value_or("truth");
    const std::string head = args.value("--head").value_or("truth");
    const auto rig_dir = args.value("--rig");
    const auto json_path = args.value("--json");
    const auto overlay = args.value("--overlay");
    auto gpu = open_gpu(args, "eval gaze");
    if (!args.finish("eval gaze")) return 2;
    if (!sequence_dir) {
        std::fprintf(stderr, "headon eval gaze: --sequence SEQDIR is required\n");
        print_help();
        return 2;
    }
    if (landmarks != "truth" && landmarks != "dlib") {
        std::fprintf(stderr, "headon eval gaze: --landmarks %s: expected truth or dlib\n", landmarks.c_str());
        return 2;
    }
    if (head != "truth" && head != "none") {
        std::fprintf(stderr, "headon eval gaze: --head %s: expected truth or none\n", head.c_str());
        return 2;
    }
    if (!gpu) return 1;
    auto sequence = io::open_sequence(*sequence_dir);
    if (!sequence) return fail(sequence.error().reason);
    const bool has_truth = !sequence->groundtruth.empty();
    gaze::GazeEvalOptions options;
    options.head_from_truth = head == "truth" && has_truth;
    if (!has_truth && landmarks == "truth")
        return fail("sequence " + quoted(sequence->dir) + " has no ground truth: use --landmarks dlib");
    std::unique_ptr<landmarks::LandmarkDetector> detector;
    if (landmarks == "dlib") {
        auto made = landmarks::make_dlib_detector();
        if (!made) return fail(made.error().reason);
        detector = std::move(*made);
        options.detector = detector.get();
    }
    if (rig_dir) {
        auto rig = io::open_rig_bundle(*rig_dir);
        if (!rig) return fail(rig.error().reason);
        if (rig->eyes_dir.empty()) return fail("rig " + quoted(std::filesystem::path(*rig_dir)) + " has no eyes/ (gaze classes)");
        auto classes = gaze::load_gaze_classes(rig->eyes_dir / "eyes.json");
        if (!classes) return fail(classes.error().reason);
        options.classes = *classes;
    }
    auto evaluation = gaze::evaluate_gaze(*gpu, *sequence, options);
    if (!evaluation) return fail(evaluation.error().reason);
    if (gpu->validation_message_count()) return fail(std::to_string(gpu->validation_message_count()) + " validation message(s)");
    const gaze::GazeEvaluation& e = *evaluation;
    std::printf("gaze over %zu frames of %s (landmarks %s, head %s): %d without a face\n", e.frames.size(),
                sequence_dir->c_str(), landmarks.c_str(), options.head_from_truth ? "truth" : "frontal", e.no_face);
    if (e.has_truth) {
        std::printf("  gaze      median %.2f deg (yaw %.2f, pitch %.2f) over %d fixation frames, %d without a pupil\n",
                    e.gaze_median_deg, e.gaze_yaw_median_deg, e.gaze_pitch_median_deg, e.scored, e.no_pupil);
        std::printf("  blinks    F1 %.3f (%d found right, %d false, %d missed frames)\n", e.blink_f1, e.blinks.true_positive,
                    e.blinks.false_positive, e.blinks.false_negative);
        std::printf("  pupils    %.2f px mean from the truth\n", e.pupil_px_mean);
        if (e.class_accuracy) std::printf("  classes   %.1f %% of fixation frames in the true class\n", 100.0 * *e.class_accuracy);
    }
    std::printf("  %.2f ms per frame (GPU %.2f ms; landmarks %.1f ms more)\n", e.ms_per_frame, e.gpu_ms_per_frame, e.landmark_ms_per_frame);
    if (overlay)
        if (auto ok = write_overlay(*overlay, *sequence, e); !ok) return fail(ok.error().reason);
    if (json_path) {
        nlohmann::json j = gaze::gaze_evaluation_json(e, true);
        j["landmarks"] = landmarks, j["head"] = options.head_from_truth ? "truth" : "frontal";
        if (auto ok = io::write_file_atomic(*json_path, j.dump(2) + "\n"); !ok) return fail("--json: " + ok.error().reason);
    }
    return 0;
}

}  // namespace headon::cli
