// `headon track --sequence DIR [--landmarks dlib|truth] [--frames N] [--out FILE.jsonl]
//  [--groundtruth] [--json FILE]`: source tracking (issue 11), RGB-D face tracking so far.
#include <chrono>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/face_model_source.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/progress.h"
#include "compute/facetrack/face_tracker.h"
#include "compute/facetrack/track_eval.h"
#include "compute/landmarks/dlib_landmarks.h"
#include "compute/landmarks/landmark_tracker.h"
#include "engine/io/atomic_file.h"
#include "engine/io/sequence.h"
#include "engine/util/quoted.h"

namespace headon::cli {

namespace {

namespace fs = std::filesystem;

void print_track_help() {
    std::puts(
        "usage: headon track --sequence DIR [options]\n"
        "\n"
        "Tracks the person in an RGB-D sequence: the face model's head pose and 53 expression weights\n"
        "per frame, by Gauss-Newton on the GPU against the depth and the 68 landmarks.\n"
        "\n"
        "  --sequence DIR        an RGB-D sequence folder (registered colour and depth)\n"
        "  --out FILE.jsonl      per-frame parameters (one JSON object per line)\n"
        "  --landmarks dlib|truth   where the 68 landmarks come from (default dlib; truth: the\n"
        "                        sequence's ground truth, to separate landmark from tracking error)\n"
        "  --frames N            only the first N frames\n"
        "  --groundtruth         evaluate against the sequence's ground truth (synthetic studio)\n"
        "  --json FILE           the figures as JSON\n"
        "  --face-model FILE     the converted face model (else --ict TARBALL is converted, ~20 s)");
}

int fail(const std::string& reason) {
    std::fprintf(stderr, "headon track: %s\n", reason.c_str());
    return 1;
}

nlohmann::json matrix_rows(const glm::dmat4& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});
    return rows;
}

}  // namespace

int run_track(Args& args) {
    if (args.flag("--help")) {
        print_track_help();
        return 0;
    }
    auto sequence_dir = args.value("--sequence");
    auto out_path = args.value("--out");
    auto json_path = args.value("--json");
    auto face_model_path = args.value("--face-model");
    const fs::path ict = args.value("--ict").value_or(std::string(HEADON_SHARED_DIR) + "/assets/ict-facekit.tar.xz");
    const std::string landmark_source = args.value("--landmarks").value_or("dlib");
    const auto frame_limit = args.integer("--frames", 1, 10'000'000);
    const bool groundtruth = args.flag("--groundtruth");
    auto gpu = open_gpu(args, "track");
    if (!args.finish("track")) return 2;
    if (!sequence_dir) {
        std::fprintf(stderr, "headon track: --sequence DIR is required\n");
        print_track_help();
        return 2;
    }
    if (landmark_source != "dlib" && landmark_source != "truth") {
        std::fprintf(stderr, "headon track: --landmarks must be dlib or truth, not %s\n",
                     headon::quoted(fs::path(landmark_source)).c_str());
        return 2;
    }
    if (!gpu) return 1;

    auto sequence = io::open_sequence(*sequence_dir);
    if (!sequence) return fail(sequence.error().reason);
    if (!sequence->info.depth || !sequence->info.depth->calibration || !sequence->info.color)
        return fail("sequence " + headon::quoted(fs::path(*sequence_dir)) +
                    " needs colour and calibrated depth (RGB-only tracking is not built yet)");
    const Intrinsics depth_camera = sequence->info.depth->calibration->pinhole;
    auto model = load_or_convert_face_model(face_model_path, ict, "track");
    if (!model) return fail(model.error().reason);
    auto model_gpu = face::FaceModelGpu::create(*gpu, *model);
    if (!model_gpu) return fail(model_gpu.error().reason);
    facetrack::FaceTrackParams params;
    params.depth.depth_scale = float(sequence->info.depth->unit_m);
    auto tracker = facetrack::FaceTracker::create(*gpu, *model, *model_gpu, depth_camera, params);
    if (!tracker) return fail(tracker.error().reason);

    const bool need_truth = groundtruth || landmark_source == "truth";
    std::vector<facetrack::FaceTruth> truth;
    if (need_truth) {
        auto read = facetrack::read_face_truth(*sequence, model->expression_count);
        if (!read) return fail(read.error().reason);
        truth = std::move(*read);
    }
    std::unique_ptr<landmarks::LandmarkDetector> detector;
    std::optional<landmarks::LandmarkTracker> landmark_tracker;
    if (landmark_source == "dlib") {
        auto made = landmarks::make_dlib_detector();
        if (!made) return fail(made.error().reason);
        detector = std::move(*made);
        landmark_tracker.emplace(*detector);
    }

    const size_t frames = std::min(sequence->frames.size(), size_t(frame_limit.value_or(int64_t(sequence->frames.size()))));
    std::vector<facetrack::TrackedFace> tracked;
    std::ostringstream lines;
    Progress progress("headon track: frame", frames);
    double wall_sum = 0, gpu_sum = 0;
    for (size_t f = 0; f < frames; ++f) {
        auto frame = io::read_frame(*sequence, f);
        if (!frame) return fail(frame.error().reason);
        std::optional<landmarks::LandmarkPoints> points;
        if (landmark_tracker) {
            if (auto face = landmark_tracker->next(landmarks::to_grey(frame->color))) points = face->points;
        } else {
            points = truth[f].landmarks_2d;
        }
        auto result = (*tracker)->track(frame->depth_raw, points);
        if (!result) return fail(result.error().reason);
        wall_sum += result->wall_ms;
        gpu_sum += result->gpu_ms;
        nlohmann::json line = {{"frame", f},
                               {"timestamp_us", sequence->frames[f].timestamp_us},
                               {"tracked", result->tracked},
                               {"head_to_camera", matrix_rows(result->model_to_camera)},
                               {"expression", result->expression}};
        if (!result->tracked) line["lost"] = result->lost_reason;
        lines << line.dump() << '\n';
        progress.update(f + 1, "%s, %u of %u points, %.0f ms", result->tracked ? "tracked" : "lost", result->dense_kept,
                        result->dense_count, result->wall_ms);
        tracked.push_back(std::move(*result));
    }
    if (out_path)
        if (auto ok = io::write_file_atomic(*out_path, lines.str()); !ok) return fail(ok.error().reason);

    nlohmann::json report = {{"frames", frames},
                             {"ms_per_frame", frames ? wall_sum / double(frames) : 0.0},
                             {"gpu_ms_per_frame", frames ? gpu_sum / double(frames) : 0.0},
                             {"landmarks", landmark_source}};
    if (!tracked.empty()) {
        nlohmann::json passes = nlohmann::json::object();
        for (const auto& [name, ms] : tracked.back().pass_ms) passes[name] = ms;
        report["last_frame_pass_ms"] = passes;
    }
    if (groundtruth) {
        const facetrack::FaceTrackEvaluation e =
            facetrack::evaluate_face_tracking(*model, sequence->info.color->calibration ? sequence->info.color->calibration->pinhole
                                                                                         : depth_camera,
                                              truth, tracked);
        report["head_rot_median_deg"] = e.head_rot_median_deg;
        report["head_trans_median_mm"] = e.head_trans_median_mm;
        report["head_rot_max_deg"] = e.head_rot_max_deg;
        report["head_trans_max_mm"] = e.head_trans_max_mm;
        report["expr_mae"] = e.expr_mae;
        report["expr_mae_active"] = e.expr_mae_active;
        report["expr_mae_inactive"] = e.expr_mae_inactive;
        report["landmark_px_mean"] = e.landmark_px_mean;
        report["lost_frames"] = e.lost_frames;
        nlohmann::json per_frame = nlohmann::json::array();
        for (const auto& fe : e.frames)
            per_frame.push_back({{"tracked", fe.tracked},
                                 {"rot_deg", fe.rotation_deg},
                                 {"trans_mm", fe.translation_mm},
                                 {"expr_mae", fe.expression_mae},
                                 {"landmark_px", fe.landmark_px}});
        report["per_frame"] = per_frame;
        std::printf("head rotation median %.2f deg (max %.2f), translation median %.2f mm (max %.2f), expression MAE %.4f "
                    "(active %.3f, inactive %.4f), landmarks %.2f px, %zu lost of %zu\n",
                    e.head_rot_median_deg, e.head_rot_max_deg, e.head_trans_median_mm, e.head_trans_max_mm, e.expr_mae,
                    e.expr_mae_active, e.expr_mae_inactive, e.landmark_px_mean, e.lost_frames, frames);
    }
    std::printf("%.1f ms per frame (GPU %.1f ms)\n", report["ms_per_frame"].get<double>(), report["gpu_ms_per_frame"].get<double>());
    if (json_path)
        if (auto ok = io::write_file_atomic(*json_path, report.dump(2) + "\n"); !ok) return fail(ok.error().reason);
    return 0;
}

}  // namespace headon::cli
