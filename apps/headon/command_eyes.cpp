// `headon eyes --sequence EYES --proxy MESH.ply --out EYEDIR [--body BODY] [--groundtruth] [--json FILE]
//              [--picture FILE.png] [--model FILE]`
// A thin command over compute/eyes/eye_calibration.h: parses, reports progress, prints the result.
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/progress.h"
#include "compute/eyes/eye_calibration.h"
#include "compute/landmarks/dlib_landmarks.h"
#include "engine/io/atomic_file.h"
#include "engine/io/image_write.h"

namespace headon::cli {

namespace {

void print_eyes_help() {
    std::puts(
        "usage: headon eyes --sequence EYES --proxy MESH.ply --out EYEDIR [options]\n"
        "  --sequence EYES     the eye-calibration recording (head still, the gaze follows a 5x3 grid)\n"
        "  --proxy MESH.ply    the fused proxy of the body calibration (headon reconstruct), with its body\n"
        "                      poses in MESH.poses.txt\n"
        "  --out EYEDIR        written atomically: class_NN.png per gaze class (15 targets + closed), eyes.json\n"
        "  --body BODY         the body-calibration sequence: its camera must be the eye sequence's\n"
        "  --groundtruth       evaluate against the synthetic ground truth (needs --body): gaze_class_accuracy,\n"
        "                      head-pose error\n"
        "  --json FILE         the result (and the evaluation) as JSON\n"
        "  --picture FILE.png  the class textures in the grid's layout, the closed one below\n"
        "  --model FILE        dlib 68-point predictor for the first frame's eye landmarks\n"
        "                      (default $HEADON_LANDMARK_MODEL or /usr/share/dlib/shape_predictor_68_face_landmarks.dat)\n"
        "  --device D --validation");
}

}  // namespace

int run_eyes(Args& args) {
    if (args.flag("--help")) {
        print_eyes_help();
        return 0;
    }
    auto sequence = args.value("--sequence");
    auto proxy = args.value("--proxy");
    auto out_dir = args.value("--out");
    auto body = args.value("--body");
    auto json_path = args.value("--json");
    auto picture_path = args.value("--picture");
    auto model = args.value("--model");
    const bool groundtruth = args.flag("--groundtruth");
    auto gpu = open_gpu(args, "eyes");
    if (!args.finish("eyes")) return 2;
    if (!sequence || !proxy || !out_dir) {
        std::fprintf(stderr, "headon eyes: --sequence EYES, --proxy MESH.ply and --out EYEDIR are required\n");
        print_eyes_help();
        return 2;
    }
    if (groundtruth && !body) {
        std::fprintf(stderr, "headon eyes: --groundtruth needs --body (the truth of the proxy's frame is the body's first frame)\n");
        return 2;
    }
    if (picture_path && std::filesystem::path(*picture_path).extension() != ".png") {
        std::fprintf(stderr, "headon eyes: --picture must end in .png, got '%s'\n", picture_path->c_str());
        return 2;
    }
    // Refused before any work rather than after it: an --out folder that cannot be written.
    const std::filesystem::path out_path(*out_dir);
    if (const auto parent = out_path.parent_path(); !parent.empty() && !std::filesystem::is_directory(parent)) {
        std::fprintf(stderr, "headon eyes: --out: the folder '%s' does not exist\n", parent.c_str());
        return 2;
    }
    if (std::filesystem::exists(out_path) && !std::filesystem::exists(out_path / "eyes.json") &&
        !(std::filesystem::is_directory(out_path) && std::filesystem::is_empty(out_path))) {
        std::fprintf(stderr, "headon eyes: --out: '%s' exists and is not an eye folder (no eyes.json): not replaced\n",
                     out_dir->c_str());
        return 2;
    }
    if (!gpu) return 1;
    auto detector = landmarks::make_dlib_detector({.model_path = model.value_or("")});
    if (!detector) {
        std::fprintf(stderr, "headon eyes: %s\n", detector.error().reason.c_str());
        return 1;
    }
    eyes::EyeCalibrationInput input{.sequence = *sequence, .proxy = *proxy, .groundtruth = groundtruth};
    if (body) input.body = *body;
    const eyes::EyeCalibrationParams params;
    std::unique_ptr<Progress> progress;
    std::string stage;
    auto calibration = eyes::calibrate_eyes(*gpu, **detector, input, params, [&](const char* s, size_t done, size_t total, const std::string& details) {
        if (stage != s) {
            if (progress) progress->end_line();
            stage = s;
            progress = std::make_unique<Progress>(std::string("headon eyes: ") + s, total);
        }
        progress->update(done, "%s", details.c_str());
    });
    if (progress) progress->end_line();
    if (!calibration) {
        std::fprintf(stderr, "headon eyes: %s\n", calibration.error().reason.c_str());
        return 1;
    }
    if (gpu->validation_message_count()) {
        std::fprintf(stderr, "headon eyes: %u validation message(s)\n", gpu->validation_message_count());
        return 1;
    }
    if (auto ok = eyes::write_eye_calibration(*out_dir, *calibration, params.grid); !ok) {
        std::fprintf(stderr, "headon eyes: %s\n", ok.error().reason.c_str());
        return 1;
    }
    if (picture_path)
        if (auto ok = io::write_png_rgb(*picture_path, eyes::eye_class_picture(*calibration, params.grid)); !ok) {
            std::fprintf(stderr, "headon eyes: %s\n", ok.error().reason.c_str());
            return 1;
        }
    const auto& g = calibration->gaze;
    size_t closed = 0, transition = 0;
    for (int label : g.labels) closed += label == params.grid.count(), transition += label < 0;
    std::printf("frames        %zu, head pose from body pose %zu, agreement %.1f %% at the first frame\n", g.labels.size(),
                calibration->start_candidate, 100 * calibration->alignments.front().agreement);
    std::printf("gaze          %d targets, %zu closed frames, %zu transition frames (blinks %s)\n", params.grid.count(), closed,
                transition, g.blinks_found ? "found" : "none found");
    std::printf("eye crop      %dx%d pixels of %.2f mm\n", calibration->crop.width, calibration->crop.height,
                1000 * calibration->crop.pixel_m);
    std::printf("output        %s\n", out_dir->c_str());
    const nlohmann::json& e = calibration->evaluation;
    if (!e.is_null()) {
        std::printf("gaze accuracy %.4f (%zu of %zu scored frames; %zu scored frames left unlabelled, counted wrong)\n",
                    e["gaze_class_accuracy"].get<double>(), e["gaze_frames_correct"].get<size_t>(),
                    e["gaze_frames_scored"].get<size_t>(), e["gaze_frames_unlabelled_scored"].get<size_t>());
        std::printf("closed        %zu of %zu true closed frames found, %zu frames labelled closed\n",
                    e["closed_frames_correct"].get<size_t>(), e["closed_frames_truth"].get<size_t>(),
                    e["closed_frames_found"].get<size_t>());
        std::printf("head pose     median %.3f deg, %.2f mm; max %.3f deg, %.2f mm (head origin)\n",
                    e["head_rotation_median_deg"].get<double>(), e["head_translation_median_mm"].get<double>(),
                    e["head_rotation_max_deg"].get<double>(), e["head_translation_max_mm"].get<double>());
    }
    std::printf("seconds       %.1f\n", calibration->seconds["total"].get<double>());
    if (json_path) {
        nlohmann::json report = {{"sequence", *sequence}, {"proxy", *proxy}, {"out", *out_dir},
                                 {"frames", g.labels.size()}, {"start_candidate", calibration->start_candidate},
                                 {"closed_frames", closed}, {"transition_frames", transition},
                                 {"blinks_found", g.blinks_found}, {"seconds", calibration->seconds}};
        if (!e.is_null()) report.update(e);
        if (auto ok = io::write_file_atomic(*json_path, report.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon eyes: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    return 0;
}

}  // namespace headon::cli
