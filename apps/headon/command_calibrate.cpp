// `headon calibrate --body DIR --eyes DIR --background DIR --out RIGDIR [--json FILE] [--groundtruth]
//                   [--face-model FILE] [--model DLIB.dat]`
// The target actor's rig from its calibration recordings (issue 9; compute/rig/calibration.h runs
// the stages): progress per stage on stderr, a summary on stdout, the rig bundle written atomically.
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/face_model_source.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/progress.h"
#include "compute/landmarks/dlib_landmarks.h"
#include "compute/rig/calibration.h"
#include "engine/io/atomic_file.h"

namespace headon::cli {

namespace {

void print_calibrate_help() {
    std::puts(
        "usage: headon calibrate --body DIR --eyes DIR --background DIR --out RIGDIR [options]\n"
        "  --body DIR          the body-calibration recording (the actor turns; neutral face)\n"
        "  --eyes DIR          the eye-calibration recording (head still, the gaze follows a 5x3 grid), same camera\n"
        "  --background DIR    the empty scene, same camera\n"
        "  --out RIGDIR        the rig bundle (docs/formats.md \"Rig bundle\"), written atomically; an existing\n"
        "                      RIGDIR is replaced only when it is a rig folder\n"
        "  --groundtruth       evaluate every stage against the synthetic studio's ground truth (docs/accuracy.md \"Rig\")\n"
        "  --json FILE         the report: per-stage summaries, seconds per stage and, with --groundtruth, the figures\n"
        "  --face-model FILE   the converted face model (else --ict TARBALL is converted, ~20 s)\n"
        "  --model FILE        dlib 68-point predictor (default: libdlib-data's)\n"
        "  --device D --validation");
}

void print_figures(const nlohmann::json& g) {
    auto number = [&](const char* key) { return g.contains(key) ? g[key].get<double>() : std::nan(""); };
    std::printf("face fit      %.2f mm mean (p95 %.2f), landmarks %.2f px\n", number("face_fit_mean_mm"),
                number("face_fit_p95_mm"), number("landmark_reproj_px"));
    std::printf("transfer      %.2f mm mean delta error, coverage %.3f\n", number("transfer_delta_error_mm"), number("transfer_coverage"));
    std::printf("joints        %.1f mm mean (torso %.1f, neck %.1f, head %.1f)\n", number("joint_error_mm"),
                number("joint_error_torso_mm"), number("joint_error_neck_mm"), number("joint_error_head_mm"));
    std::printf("refinement    head %.3f deg / %.2f mm, torso %.3f deg / %.2f mm (median; fused whole proxy %.3f deg / %.2f mm)\n",
                number("refined_head_deg_median"), number("refined_head_mm_median"), number("refined_torso_deg_median"),
                number("refined_torso_mm_median"), number("fused_head_deg_median"), number("fused_head_mm_median"));
    std::printf("segmentation  IoU %.4f (per-frame GrabCut %.4f), flicker %.5f (per-frame %.5f)\n", number("segmentation_iou"),
                number("segmentation_iou_per_frame_grabcut"), number("flicker"), number("flicker_per_frame_grabcut"));
    std::printf("eyes          gaze class accuracy %.4f\n", number("gaze_class_accuracy"));
}

}  // namespace

int run_calibrate(Args& args) {
    if (args.flag("--help")) {
        print_calibrate_help();
        return 0;
    }
    rig::CalibrationInput input;
    auto body = args.value("--body");
    auto eyes = args.value("--eyes");
    auto background = args.value("--background");
    auto out = args.value("--out");
    auto json_path = args.value("--json");
    auto face_model_path = args.value("--face-model");
    auto dlib_model = args.value("--model");
    const std::filesystem::path ict =
        args.value("--ict").value_or(std::string(HEADON_SHARED_DIR) + "/assets/ict-facekit.tar.xz");
    input.groundtruth = args.flag("--groundtruth");
    auto gpu = open_gpu(args, "calibrate");
    if (!args.finish("calibrate")) return 2;
    if (!body || !eyes || !background || !out) {
        std::fprintf(stderr, "headon calibrate: --body DIR, --eyes DIR, --background DIR and --out RIGDIR are required\n");
        print_calibrate_help();
        return 2;
    }
    if (!gpu) return 1;
    input.body = *body;
    input.eyes = *eyes;
    input.background = *background;
    auto fail = [](const std::string& reason) {
        std::fprintf(stderr, "headon calibrate: %s\n", reason.c_str());
        return 1;
    };
    auto model = load_or_convert_face_model(face_model_path, ict, "calibrate");
    if (!model) return fail(model.error().reason);
    auto model_gpu = face::FaceModelGpu::create(*gpu, *model);
    if (!model_gpu) return fail(model_gpu.error().reason);
    landmarks::DlibDetectorOptions detector_options;
    if (dlib_model) detector_options.model_path = *dlib_model;
    auto detector = landmarks::make_dlib_detector(detector_options);
    if (!detector) return fail(detector.error().reason);

    std::unique_ptr<Progress> progress;
    std::string current;
    auto on_progress = [&](const std::string& stage, size_t done, size_t total) {
        if (stage != current) {
            if (progress) progress->end_line();
            current = stage;
            progress = std::make_unique<Progress>("headon calibrate: " + stage, total);
        }
        if (total) progress->update(done);
        else progress->update(1);
    };
    auto report = rig::calibrate_rig(*gpu, *model, *model_gpu, **detector, input, *out, {}, on_progress);
    if (progress) progress->end_line();
    progress.reset();
    if (!report) return fail(report.error().reason);
    if (gpu->validation_message_count()) return fail(std::to_string(gpu->validation_message_count()) + " validation message(s)");

    const nlohmann::json& r = *report;
    std::printf("rig           %s\n", out->c_str());
    std::printf("proxy         %zu vertices, %zu triangles from %zu frames\n", r["fusion"]["vertices"].get<size_t>(),
                r["fusion"]["triangles"].get<size_t>(), r["fusion"]["frames"].get<size_t>());
    std::printf("blendshapes   %zu moving vertices\n", r["transfer"]["moving_vertices"].get<size_t>());
    std::printf("eyes          %zu classes from %zu frames\n", r["eyes"]["classes"].get<size_t>(), r["eyes"]["frames"].get<size_t>());
    std::printf("seconds      ");
    for (const char* stage : {"fusion", "eyes", "landmarks", "face_fit", "transfer", "skeleton", "skinning", "refinement",
                              "segmentation", "write", "total"})
        if (r["seconds"].contains(stage)) std::printf(" %s %.1f", stage, r["seconds"][stage].get<double>());
    std::printf("\n");
    if (r.contains("groundtruth")) print_figures(r["groundtruth"]);
    if (json_path) {
        nlohmann::json j = r;
        if (r.contains("groundtruth")) j.update(r["groundtruth"]);  // the figures at the top level too, for scripts
        if (auto ok = io::write_file_atomic(*json_path, j.dump(2) + "\n"); !ok) return fail("--json: " + ok.error().reason);
    }
    return 0;
}

}  // namespace headon::cli
