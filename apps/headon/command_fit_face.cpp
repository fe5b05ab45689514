// `headon fit-face --sequence BODY --proxy MESH.ply [--frame N] [--stride K] [--face-model FILE]
//                  [--groundtruth] [--json FILE] [--picture FILE.png]`
// One stage of the calibration, runnable alone (issue 9 items 2–3): the frontal frame's landmarks
// lifted onto the fused proxy and the face model fitted to the proxy on the GPU
// (compute/facefit). The proxy and its poses are what `headon reconstruct` wrote.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/face_model_source.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/progress.h"
#include "compute/facefit/face_fit.h"
#include "compute/facefit/face_fit_eval.h"
#include "compute/facefit/face_fit_picture.h"
#include "compute/facefit/frontal_frame.h"
#include "compute/facefit/landmark_lifting.h"
#include "compute/landmarks/dlib_landmarks.h"
#include "engine/io/atomic_file.h"
#include "engine/io/image_write.h"
#include "engine/io/mesh_file.h"
#include "engine/io/sequence.h"
#include "engine/io/sequence_json.h"
#include "engine/io/tum_trajectory.h"
#include "engine/util/quoted.h"

namespace headon::cli {

namespace {

void print_fit_face_help() {
    std::puts(
        "usage: headon fit-face --sequence BODY --proxy MESH.ply [options]\n"
        "  --sequence BODY     the body-calibration sequence the proxy was fused from\n"
        "  --proxy MESH.ply    the proxy (`headon reconstruct --out MESH.ply`; its poses MESH.poses.txt beside it)\n"
        "  --frame N           the frontal frame (default: the most frontal of every --stride-th frame,\n"
        "                      judged by the detected landmarks)\n"
        "  --stride K          frames between landmark searches, 1 .. 1000 (default 5)\n"
        "  --face-model FILE   the converted face model (else --ict TARBALL is converted, ~20 s)\n"
        "  --groundtruth       compare with the synthetic studio's ground truth (docs/accuracy.md \"Face fit\")\n"
        "  --json FILE         the fit (pose, coefficients), its statistics and, with --groundtruth, its errors\n"
        "  --picture FILE.png  the fitted face over the frontal frame, landmarks detected (green) and fitted (red)\n"
        "  --device D --validation");
}

}  // namespace

int run_fit_face(Args& args) {
    if (args.flag("--help")) {
        print_fit_face_help();
        return 0;
    }
    auto sequence_dir = args.value("--sequence");
    auto proxy_path = args.value("--proxy");
    auto face_model_path = args.value("--face-model");
    const std::filesystem::path ict =
        args.value("--ict").value_or(std::string(HEADON_SHARED_DIR) + "/assets/ict-facekit.tar.xz");
    auto json_path = args.value("--json");
    auto picture_path = args.value("--picture");
    const auto frame_option = args.integer("--frame", 0, 10'000'000);
    const int stride = args.integer("--stride", 5, 1, 1000);
    const bool groundtruth = args.flag("--groundtruth");
    auto gpu = open_gpu(args, "fit-face");
    if (!args.finish("fit-face")) return 2;
    if (!sequence_dir || !proxy_path) {
        std::fprintf(stderr, "headon fit-face: --sequence BODY and --proxy MESH.ply are required\n");
        print_fit_face_help();
        return 2;
    }
    if (!gpu) return 1;
    auto fail = [](const std::string& reason) {
        std::fprintf(stderr, "headon fit-face: %s\n", reason.c_str());
        return 1;
    };
    const auto start = std::chrono::steady_clock::now();
    auto seconds_since = [](std::chrono::steady_clock::time_point t) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };

    auto sequence = io::open_sequence(*sequence_dir);
    if (!sequence) return fail(sequence.error().reason);
    if (!sequence->info.color || !sequence->info.color->calibration)
        return fail("sequence " + headon::quoted(std::filesystem::path(*sequence_dir)) + " has no calibrated colour stream");
    const Intrinsics intrinsics = sequence->info.color->calibration->pinhole;
    auto proxy = io::read_ply(*proxy_path);
    if (!proxy) return fail(proxy.error().reason);
    const std::filesystem::path poses_path = std::filesystem::path(*proxy_path).replace_extension(".poses.txt");
    auto poses = io::read_tum_trajectory(poses_path);
    if (!poses) return fail(poses.error().reason);
    // Pose k (the depth camera's, the proxy's frame) belongs to the sequence frame with its timestamp;
    // the landmarks are found in the colour camera, depth_to_color away.
    glm::dmat4 color_to_depth(1.0);
    if (sequence->info.depth_to_color)
        color_to_depth = glm::inverse(*sequence->info.depth_to_color);
    else
        std::fprintf(stderr, "headon fit-face: %s does not say where the colour camera is relative to the depth camera: "
                             "taken as the same camera, so the landmarks may land off the proxy\n",
                     headon::quoted(std::filesystem::path(*sequence_dir)).c_str());
    std::vector<std::optional<glm::dmat4>> proxy_from_camera(sequence->frames.size());
    const auto matched = io::poses_at_times(*poses, io::frame_times_us(*sequence));
    for (size_t f = 0; f < matched.size(); ++f)
        if (matched[f]) proxy_from_camera[f] = io::to_matrix(*matched[f]) * color_to_depth;
    size_t proxy_frame = sequence->frames.size();
    for (size_t f = 0; f < proxy_from_camera.size() && proxy_frame == sequence->frames.size(); ++f)
        if (proxy_from_camera[f]) proxy_frame = f;
    if (proxy_frame == sequence->frames.size())
        return fail(quoted(poses_path) + " has no pose at a timestamp of " + headon::quoted(std::filesystem::path(*sequence_dir)) +
                    ": the proxy was fused from another sequence");

    auto model = load_or_convert_face_model(face_model_path, ict, "fit-face");
    if (!model) return fail(model.error().reason);
    auto model_gpu = face::FaceModelGpu::create(*gpu, *model);
    if (!model_gpu) return fail(model_gpu.error().reason);
    auto detector = landmarks::make_dlib_detector();
    if (!detector) return fail(detector.error().reason);

    // The frontal frame: the most symmetric landmarks among the frames the proxy has poses for.
    const auto landmarks_start = std::chrono::steady_clock::now();
    std::vector<size_t> candidates;
    if (frame_option) {
        if (size_t(*frame_option) >= sequence->frames.size() || !proxy_from_camera[size_t(*frame_option)])
            return fail("--frame " + std::to_string(*frame_option) + ": no such frame with a proxy pose");
        candidates.push_back(size_t(*frame_option));
    } else {
        for (size_t f = proxy_frame; f < sequence->frames.size(); f += size_t(stride))
            if (proxy_from_camera[f]) candidates.push_back(f);
    }
    Progress progress("headon fit-face: landmarks, frame", candidates.size());
    auto found = facefit::find_frontal_frame(*sequence, candidates, **detector, [&](size_t done, size_t, size_t frame, size_t faces) {
        progress.update(done, "(%zu), %zu faces", frame, faces);
    });
    if (!found) return fail(found.error().reason);
    const std::optional<facefit::FrontalFrame>& frontal = *found;
    progress.end_line();
    if (!frontal)
        return fail("no face found in " + headon::quoted(std::filesystem::path(*sequence_dir)) + " (searched " + std::to_string(candidates.size()) +
                    " frames): a body-calibration sequence must show the face");
    const facefit::LiftedLandmarks lifted =
        facefit::lift_landmarks(frontal->points, intrinsics, *proxy_from_camera[frontal->frame], *proxy);
    const double landmarks_s = seconds_since(landmarks_start);
    std::fprintf(stderr, "headon fit-face: frontal frame %zu (yaw score %.3f), %zu of 68 landmarks on the proxy\n",
                 frontal->frame, frontal->yaw_score, lifted.lifted);

    const auto fit_start = std::chrono::steady_clock::now();
    facefit::FaceFitInput input{.proxy = &*proxy, .landmarks = lifted.points, .landmark_weights = lifted.weights};
    auto fit = facefit::fit_face_model(*gpu, *model, *model_gpu, input);
    if (!fit) return fail(fit.error().reason);
    const double fit_s = seconds_since(fit_start);
    std::printf("face fit: %u iterations (%u accepted, %u rejected, %u singular), energy %.4g, %u of %u dense "
                "constraints kept, landmarks %.2f mm rms, GPU %.0f ms, %.1f s\n",
                fit->iterations, fit->accepted_steps, fit->rejected_steps, fit->failed_solves, fit->energy,
                fit->dense_kept, fit->dense_constraints, fit->landmark_rms_mm, fit->gpu_ms, fit_s);

    for (const auto& [pass, ms] : fit->pass_ms) std::printf("  %-26s %9.1f ms\n", pass.c_str(), ms);
    nlohmann::json json = {{"frontal_frame", frontal->frame},
                           {"frontal_yaw_score", frontal->yaw_score},
                           {"landmarks_lifted", lifted.lifted},
                           {"model_to_proxy", io::rigid_rows_json(fit->model_to_proxy)},
                           {"identity", fit->identity},
                           {"expression", fit->expression},
                           {"energy", fit->energy},
                           {"iterations", fit->iterations},
                           {"accepted_steps", fit->accepted_steps},
                           {"rejected_steps", fit->rejected_steps},
                           {"failed_solves", fit->failed_solves},
                           {"dense_constraints", fit->dense_constraints},
                           {"dense_kept", fit->dense_kept},
                           {"landmark_rms_mm", fit->landmark_rms_mm},
                           {"gpu_ms", fit->gpu_ms},
                           {"seconds", {{"landmarks", landmarks_s}, {"fit", fit_s}, {"total", 0.0}}}};
    const glm::dmat4 camera_from_proxy = glm::inverse(*proxy_from_camera[frontal->frame]);
    if (groundtruth) {
        auto truth = facefit::load_face_fit_truth(*sequence, proxy_frame, frontal->frame);
        if (!truth) return fail(truth.error().reason);
        const facefit::FaceFitErrors e = facefit::evaluate_face_fit(*model, *fit, *truth, intrinsics, camera_from_proxy);
        std::printf("ground truth: face %.2f mm mean (p95 %.2f, max %.2f; full face area %.2f; shape alone %.2f; rigid "
                    "start %.2f), landmarks %.2f px (inner %.2f)\n",
                    e.face_mean_mm, e.face_p95_mm, e.face_max_mm, e.full_face_mean_mm, e.shape_mean_mm, e.initial_face_mean_mm,
                    e.landmark_reproj_px, e.landmark_reproj_inner_px);
        json["face_fit_mean_mm"] = e.face_mean_mm;
        json["face_fit_p95_mm"] = e.face_p95_mm;
        json["face_fit_max_mm"] = e.face_max_mm;
        json["face_fit_full_face_mean_mm"] = e.full_face_mean_mm;
        json["face_fit_rigid_start_mean_mm"] = e.initial_face_mean_mm;
        json["face_fit_shape_mean_mm"] = e.shape_mean_mm;
        std::printf("ground truth by region (mean / tangential / normal mm):");
        for (const facefit::FaceRegionError& r : e.regions) {
            std::printf(" %s %.2f/%.2f/%+.2f", r.name.c_str(), r.mean_mm, r.tangential_mm, r.normal_mm);
            json["face_fit_regions"][r.name] = {{"vertices", r.vertices},
                                                {"mean_mm", r.mean_mm},
                                                {"tangential_mm", r.tangential_mm},
                                                {"normal_mm", r.normal_mm}};
        }
        std::printf("\n");
        json["landmark_reproj_px"] = e.landmark_reproj_px;
        json["landmark_reproj_inner_px"] = e.landmark_reproj_inner_px;
    }
    if (picture_path) {
        auto frame = io::read_frame(*sequence, frontal->frame, {.color = true, .depth = false});
        if (!frame) return fail(frame.error().reason);
        const auto posed = facefit::posed_model(*model, fit->identity, fit->expression, fit->model_to_proxy);
        if (auto ok = io::write_png_rgb(*picture_path, facefit::face_fit_picture(frame->color, *model, posed, intrinsics,
                                                                                 camera_from_proxy, frontal->points));
            !ok)
            return fail(ok.error().reason);
    }
    json["seconds"]["total"] = seconds_since(start);
    if (json_path)
        if (auto ok = io::write_file_atomic(*json_path, json.dump(2) + "\n"); !ok) return fail(ok.error().reason);
    return 0;
}

}  // namespace headon::cli
