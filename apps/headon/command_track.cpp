// `headon track --sequence DIR [--rgb-only] [--out FILE.jsonl] [--rig RIGDIR] [--landmarks dlib|truth]
//  [--frames N] [--groundtruth] [--json FILE]`: source tracking (issue 11) — face pose and
// expression, torso, gaze and blinks per frame of an RGB-D sequence; of an RGB-only one (or with
// --rgb-only) the face from the landmarks alone, gaze and blinks, no torso.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/face_model_source.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/progress.h"
#include "apps/headon/source_camera.h"
#include "compute/face/blendshape_reference.h"
#include "compute/facefit/face_fit_picture.h"
#include "compute/facetrack/source_tracker.h"
#include "compute/facetrack/track_eval.h"
#include "compute/landmarks/dlib_landmarks.h"
#include "compute/landmarks/landmark_tracker.h"
#include "compute/reenact/motion_transfer.h"
#include "compute/vbr/render_params.h"
#include "engine/io/atomic_file.h"
#include "engine/io/frame_sink.h"
#include "engine/io/rig_bundle.h"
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
        "(Gauss-Newton on the GPU against the depth and the 68 landmarks), the torso (a proxy from the\n"
        "first 20 frames, then ICP), the gaze and blinks. Without depth (an RGB-only sequence, or\n"
        "--rgb-only) the face is fitted to the 68 landmarks in 2-D and the torso is not tracked.\n"
        "\n"
        "  --sequence DIR        a sequence folder: registered colour and depth, or colour only\n"
        "  --rgb-only            ignore the sequence's depth (the default when it has none)\n"
        "  --out FILE.jsonl      per-frame parameters, one JSON object per line (docs/formats.md,\n"
        "                        \"Tracking output\"); with --rig, lines `headon render --params` reads\n"
        "  --rig RIGDIR          a target rig: its face placed where the tracked head is, the body\n"
        "                        following the tracked torso, as its joint rotations; the gaze as its classes\n"
        "  --landmarks dlib|truth   where the 68 landmarks come from (default dlib; truth: the\n"
        "                        sequence's ground truth, to separate landmark from tracking error)\n"
        "  --frames N            only the first N frames\n"
        "  --groundtruth         evaluate against the sequence's ground truth (synthetic studio)\n"
        "  --json FILE           the figures as JSON (landmark_px_detector_mean and jitter_px_still:\n"
        "                        the model's 68 landmarks against the detector's, without ground truth too)\n"
        "  --overlay OUT.mp4|DIR the tracked face model shaded over the input, the landmarks found (green) and\n"
        "                        the model's (red); a lost frame as it is, an unreadable one black\n"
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

// The tracker's own fields of a frame (docs/formats.md, "Tracking output").
nlohmann::ordered_json tracking_json(const facetrack::SourceFrame& f) {
    nlohmann::ordered_json t;
    t["face_tracked"] = f.face.tracked;
    if (!f.face.tracked) t["face_lost"] = f.face.lost_reason;
    t["head_to_camera"] = matrix_rows(f.face.model_to_camera);
    if (f.torso) {
        t["torso_from_rest"] = matrix_rows(f.torso->camera_from_rest);
        t["torso_lost"] = f.torso->lost;
    } else {
        t["torso_building"] = f.torso_building;
    }
    if (f.gaze)
        t["gaze"] = {{"valid", f.gaze->valid}, {"yaw_deg", f.gaze->yaw_deg}, {"pitch_deg", f.gaze->pitch_deg},
                     {"closed", f.gaze->closed}, {"closure", {f.gaze->closure[0], f.gaze->closure[1]}}};
    return t;
}

}  // namespace

int run_track(Args& args) {
    if (args.flag("--help")) {
        print_track_help();
        return 0;
    }
    auto sequence_dir = args.value("--sequence");
    auto out_path = args.value("--out");
    auto overlay_path = args.value("--overlay");
    auto rig_dir = args.value("--rig");
    auto json_path = args.value("--json");
    auto face_model_path = args.value("--face-model");
    const fs::path ict = args.value("--ict").value_or(std::string(HEADON_SHARED_DIR) + "/assets/ict-facekit.tar.xz");
    const std::string landmark_source = args.value("--landmarks").value_or("dlib");
    const auto frame_limit = args.integer("--frames", 1, 10'000'000);
    const bool groundtruth = args.flag("--groundtruth");
    const bool rgb_only_asked = args.flag("--rgb-only");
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
    const std::string named = "sequence " + headon::quoted(fs::path(*sequence_dir));
    auto chosen = choose_source_camera(sequence->info, rgb_only_asked, named);
    if (!chosen) return fail(chosen.error().reason);
    const bool has_depth = sequence->info.depth && sequence->info.depth->calibration;
    const bool rgb_only = chosen->rgb_only;
    const Intrinsics camera = chosen->camera;
    const bool assumed_intrinsics = chosen->assumed_intrinsics;
    if (assumed_intrinsics)
        std::printf("%s has no colour intrinsics: assuming a 60 deg horizontal field of view (fx = fy = %.1f)\n", named.c_str(), camera.fx);
    // The studio's ground truth is in the depth camera: only comparable when that is the colour's.
    if (rgb_only && groundtruth && has_depth && !(sequence->info.depth_to_color && *sequence->info.depth_to_color == glm::dmat4(1.0)))
        return fail(named + ": --groundtruth with --rgb-only needs colour and depth to be one camera");
    std::optional<io::RigBundle> rig;
    // The rig's face placed on the source's head (compute/reenact/motion_transfer.h, "source_aligned").
    std::optional<reenact::MotionTransfer> transfer;
    if (rig_dir) {
        auto opened = io::open_rig_bundle(*rig_dir);
        if (!opened) return fail(opened.error().reason);
        rig = std::move(*opened);
        auto made = reenact::MotionTransfer::create(*rig, reenact::TransferReference::source_aligned);
        if (!made) return fail(made.error().reason);
        transfer = std::move(*made);
    }
    auto model = load_or_convert_face_model(face_model_path, ict, "track");
    if (!model) return fail(model.error().reason);
    if (rig && rig->mesh.morphs.target_count() != model->expression_count)
        return fail("the rig " + headon::quoted(fs::path(*rig_dir)) + " has " + std::to_string(rig->mesh.morphs.target_count()) +
                    " morph targets, the face model " + std::to_string(model->expression_count) + " expressions");
    auto model_gpu = face::FaceModelGpu::create(*gpu, *model);
    if (!model_gpu) return fail(model_gpu.error().reason);
    facetrack::SourceTrackerParams params;
    params.rgb_only = rgb_only;
    if (has_depth) params.face.depth.depth_scale = float(sequence->info.depth->unit_m);
    auto tracker = facetrack::SourceTracker::create(*gpu, *model, *model_gpu, camera, params);
    if (!tracker) return fail(tracker.error().reason);
    if (rig && !rig->eyes_dir.empty()) {
        auto classes = gaze::load_gaze_classes(rig->eyes_dir / "eyes.json");
        if (!classes) return fail(classes.error().reason);
        (*tracker)->set_gaze_classes(std::move(*classes));
    }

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
    std::vector<facetrack::SourceFrame> tracked;
    std::vector<std::optional<landmarks::LandmarkPoints>> detected;  // per frame, for the detector agreement
    const Image<uint16_t> no_depth;  // RGB-only: the depth is never read
    std::ostringstream lines;
    Progress progress("headon track: frame", frames);
    double wall_sum = 0, face_gpu_sum = 0;
    size_t unreadable = 0;
    // The overlay (paper Fig. 7's face part): the tracked face model shaded over the input, the
    // landmarks found (green) and the model's (red), as the face fit's picture draws them.
    std::optional<io::FrameSink> overlay;
    if (overlay_path) {
        auto sink = io::FrameSink::create(*overlay_path, 30.0, sequence->info.color->width, sequence->info.color->height);
        if (!sink) return fail("--overlay: " + sink.error().reason);
        overlay.emplace(std::move(*sink));
    }
    vbr::FrameParams last_params;  // repeated for an unreadable frame
    last_params.pose.expression.assign(model->expression_count, 0.0);
    for (size_t f = 0; f < frames; ++f) {
        auto frame = io::read_frame(*sequence, f);
        if (!frame) {
            // A corrupt frame mid-way loses that frame only: it is marked lost (its line repeats the
            // last parameters with the reason), the track goes on, and the exit status says so.
            progress.end_line();
            std::fprintf(stderr, "headon track: %s: the frame is marked lost\n", frame.error().reason.c_str());
            ++unreadable;
            facetrack::SourceFrame lost;
            lost.face.tracked = false;
            lost.face.lost_reason = frame.error().reason;
            last_params.frame = f;
            last_params.timestamp_us = sequence->frames[f].timestamp_us;
            nlohmann::ordered_json line = vbr::render_params_json(last_params);
            if (!rig) {
                line.erase("torso");
                line.erase("neck");
                line.erase("head");
            }
            line["tracking"] = {{"face_tracked", false}, {"frame_error", frame.error().reason}};
            lines << line.dump() << '\n';
            tracked.push_back(std::move(lost));
            detected.emplace_back();
            if (overlay)  // a black frame keeps the overlay's timing
                if (auto ok = overlay->write(Image<glm::u8vec3>(sequence->info.color->width, sequence->info.color->height)); !ok)
                    return fail("--overlay: " + ok.error().reason);
            continue;
        }
        const auto start = std::chrono::steady_clock::now();
        std::optional<landmarks::LandmarkPoints> points;
        if (landmark_tracker) {
            if (auto face = landmark_tracker->next(landmarks::to_grey(frame->color))) points = face->points;
        } else {
            points = truth[f].landmarks_2d;
        }
        auto result = (*tracker)->track(frame->color, rgb_only ? no_depth : frame->depth_raw, points);
        if (!result) return fail(result.error().reason);
        wall_sum += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        face_gpu_sum += result->face.gpu_ms;

        vbr::FrameParams p;
        p.frame = f;
        p.timestamp_us = sequence->frames[f].timestamp_us;
        p.pose.expression = result->face.expression;
        if (rig) {
            reenact::SourceMotion motion{.face_tracked = result->face.tracked,
                                         .head_to_camera = result->face.model_to_camera,
                                         .expression = result->face.expression};
            if (result->torso && !result->torso->lost) motion.torso_from_rest = result->torso->camera_from_rest;
            // Until the face is first found the rig stays at its rest.
            p.pose = transfer->next(motion).pose;
            p.pose.expression = result->face.expression;
            if (result->gaze && result->gaze->closed) p.eyes_closed = true;
            else if (result->gaze && result->gaze->valid) p.gaze_class = result->gaze->gaze_class;
        }
        last_params = p;
        nlohmann::ordered_json line = vbr::render_params_json(p);
        if (!rig) {  // no skeleton to express the motions on: the tracker's fields only
            line.erase("torso");
            line.erase("neck");
            line.erase("head");
        }
        line["tracking"] = tracking_json(*result);
        lines << line.dump() << '\n';
        if (rgb_only)
            progress.update(f + 1, "face %s (landmarks %.1f px, %u photometric points), no torso (RGB-only)",
                            result->face.tracked ? "tracked" : "lost", result->face.landmark_px, result->face.photometric_count);
        else
            progress.update(f + 1, "face %s (%u of %u points), torso %s", result->face.tracked ? "tracked" : "lost",
                            result->face.dense_kept, result->face.dense_count,
                            result->torso ? (result->torso->lost ? "lost" : "tracked") : (result->torso_building ? "building" : "none"));
        if (overlay) {
            Image<glm::u8vec3> picture = frame->color;
            if (result->face.tracked) {
                std::vector<double> coefficients = result->face.identity;
                coefficients.insert(coefficients.end(), result->face.expression.begin(), result->face.expression.end());
                picture = facefit::face_fit_picture(frame->color, *model, face::reference::evaluate(*model, coefficients), camera,
                                                    result->face.model_to_camera, points.value_or(landmarks::LandmarkPoints{}));
            }
            if (auto ok = overlay->write(picture); !ok) return fail("--overlay: " + ok.error().reason);
        }
        tracked.push_back(std::move(*result));
        detected.push_back(points);
    }
    if (overlay)
        if (auto ok = overlay->finish(); !ok) return fail("--overlay: " + ok.error().reason);
    if (out_path)
        if (auto ok = io::write_file_atomic(*out_path, lines.str()); !ok) return fail(ok.error().reason);

    nlohmann::json report = {{"frames", frames},
                             {"ms_per_frame", frames ? wall_sum / double(frames) : 0.0},
                             {"face_gpu_ms_per_frame", frames ? face_gpu_sum / double(frames) : 0.0},
                             {"landmarks", landmark_source},
                             {"rgb_only", rgb_only},
                             {"assumed_intrinsics", assumed_intrinsics}};
    size_t face_lost = 0;
    for (const auto& f : tracked) face_lost += f.face.tracked ? 0 : 1;
    report["face_lost_frames"] = face_lost;
    if (rgb_only) {  // frames whose solve had the photometric term (once the albedo exists, not at restarts or fast motion)
        size_t photometric = 0;
        for (const auto& f : tracked) photometric += f.face.photometric_count > 0 ? 1 : 0;
        report["photometric_frames"] = photometric;
    }
    if (face_lost) std::printf("the face was lost in %zu of %zu frames (their lines say why)\n", face_lost, frames);
    if (!tracked.empty()) {
        nlohmann::json passes = nlohmann::json::object();
        for (const auto& [name, ms] : tracked.back().face.pass_ms) passes[name] = ms;
        report["last_frame_face_pass_ms"] = passes;
    }
    {
        std::vector<facetrack::TrackedFace> faces;
        for (const auto& f : tracked) faces.push_back(f.face);
        const facetrack::DetectorAgreement a = facetrack::evaluate_against_detector(*model, camera, detected, faces);
        report["landmark_px_detector_mean"] = a.landmark_px_mean;
        report["landmark_px_detector_mean_17_67"] = a.landmark_px_mean_fixed;
        report["still_frames"] = a.still_frames;
        report["jitter_px_still"] = a.jitter_px;
        report["detector_jitter_px_still"] = a.detector_jitter_px;
        // Without ground truth the detector's landmarks are the reference (with it, the truth's below).
        if (!groundtruth) report["landmark_px_mean"] = a.landmark_px_mean;
        std::printf("landmarks: the model's 68 at %.2f px from the %s ones (17-67: %.2f px) over %zu frames; jitter on %zu "
                    "still frames %.2f px per frame (the detector's %.2f)\n",
                    a.landmark_px_mean, landmark_source.c_str(), a.landmark_px_mean_fixed, a.frames, a.still_frames,
                    a.jitter_px, a.detector_jitter_px);
    }
    if (groundtruth) {
        const facetrack::SourceTrackEvaluation e = facetrack::evaluate_source_tracking(*model, camera, truth, tracked);
        report["head_rot_median_deg"] = e.face.head_rot_median_deg;
        report["head_trans_median_mm"] = e.face.head_trans_median_mm;
        report["head_rot_max_deg"] = e.face.head_rot_max_deg;
        report["head_trans_max_mm"] = e.face.head_trans_max_mm;
        report["expr_mae"] = e.face.expr_mae;
        report["expr_mae_active"] = e.face.expr_mae_active;
        report["expr_mae_inactive"] = e.face.expr_mae_inactive;
        report["landmark_px_mean"] = e.face.landmark_px_mean;
        report["lost_frames"] = e.face.lost_frames;
        report["torso_rot_median_deg"] = e.torso_rot_median_deg;
        report["torso_rot_max_deg"] = e.torso_rot_max_deg;
        report["torso_frames"] = e.torso_frames;
        report["gaze_median_deg"] = e.gaze_median_deg;
        report["gaze_scored_frames"] = e.gaze_scored;
        report["blink_f1"] = e.blink_f1;
        report["blinks"] = {{"true_positive", e.blink_true_positive}, {"false_positive", e.blink_false_positive},
                            {"false_negative", e.blink_false_negative}};
        nlohmann::json per_frame = nlohmann::json::array();
        for (const auto& fe : e.face.frames)
            per_frame.push_back({{"tracked", fe.tracked},
                                 {"rot_deg", fe.rotation_deg},
                                 {"trans_mm", fe.translation_mm},
                                 {"expr_mae", fe.expression_mae},
                                 {"landmark_px", fe.landmark_px}});
        report["per_frame"] = per_frame;
        std::printf("face: head rotation median %.2f deg (max %.2f), translation median %.2f mm (max %.2f), expression MAE "
                    "%.4f (active %.3f, inactive %.4f), landmarks %.2f px, %zu lost of %zu\n",
                    e.face.head_rot_median_deg, e.face.head_rot_max_deg, e.face.head_trans_median_mm, e.face.head_trans_max_mm,
                    e.face.expr_mae, e.face.expr_mae_active, e.face.expr_mae_inactive, e.face.landmark_px_mean,
                    e.face.lost_frames, frames);
        std::printf("torso: rotation median %.2f deg (max %.2f) over %zu frames; gaze: median %.1f deg over %zu frames; "
                    "blinks F1 %.2f\n",
                    e.torso_rot_median_deg, e.torso_rot_max_deg, e.torso_frames, e.gaze_median_deg, e.gaze_scored, e.blink_f1);
    }
    std::printf("%.1f ms per frame (face GPU %.1f ms)\n", report["ms_per_frame"].get<double>(),
                report["face_gpu_ms_per_frame"].get<double>());
    report["unreadable_frames"] = unreadable;
    if (json_path)
        if (auto ok = io::write_file_atomic(*json_path, report.dump(2) + "\n"); !ok) return fail(ok.error().reason);
    if (unreadable) return fail(std::to_string(unreadable) + " of " + std::to_string(frames) +
                                " frames could not be read (marked lost; the output holds every frame)");
    return 0;
}

}  // namespace headon::cli
