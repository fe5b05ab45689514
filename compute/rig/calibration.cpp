#include "compute/rig/calibration.h"

#include <chrono>
#include <cmath>

#include "compute/body/skeleton_eval.h"
#include "compute/depth/depth_background.h"
#include "compute/facefit/face_fit.h"
#include "compute/facefit/face_fit_eval.h"
#include "compute/facefit/frontal_frame.h"
#include "compute/facefit/landmark_lifting.h"
#include "compute/segmentation/segment_sequence.h"
#include "compute/segmentation/segmentation_io.h"
#include "compute/segmentation/segmentation_metrics.h"
#include "compute/transfer/transfer.h"
#include "compute/transfer/transfer_eval.h"
#include "engine/io/image_mat.h"
#include "engine/io/rig_bundle.h"
#include "engine/io/sequence_json.h"
#include "engine/io/tum_trajectory.h"
#include "engine/util/quoted.h"

namespace headon::rig {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

nlohmann::json camera_json(const Intrinsics& k) {
    return {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy},
            {"convention", "pixel centres at +0.5 (engine/util/camera.h)"}};
}

bool same_camera(const Intrinsics& a, const Intrinsics& b) {
    auto near = [](double x, double y) { return std::abs(x - y) <= 1e-6 * std::max(1.0, std::abs(x)); };
    return a.width == b.width && a.height == b.height && near(a.fx, b.fx) && near(a.fy, b.fy) && near(a.cx, b.cx) &&
           near(a.cy, b.cy);
}

std::string describe(const Intrinsics& k) {
    char text[128];
    std::snprintf(text, sizeof(text), "%dx%d, fx %.1f fy %.1f cx %.1f cy %.1f", k.width, k.height, k.fx, k.fy, k.cx, k.cy);
    return text;
}

// The checks that need no GPU, before any stage runs.
struct OpenedInputs {
    io::Sequence body;
    std::unique_ptr<io::RgbdSource> body_depth;
    Intrinsics colour, depth;
    glm::dmat4 depth_to_color{1.0};
    Image<uint16_t> background;
};

Result<OpenedInputs> open_inputs(const CalibrationInput& input, const fs::path& out) {
    std::error_code ec;
    const fs::path parent = out.lexically_normal().parent_path();
    if (!parent.empty() && !fs::is_directory(parent, ec)) return make_error("--out: the folder " + quoted(parent) + " does not exist");
    if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && (fs::is_empty(out, ec) || fs::exists(out / "rig.json", ec))))
        return make_error("--out: " + quoted(out) + " exists and is not a rig folder (no rig.json): not replaced");
    for (const auto& [option, dir] : {std::pair{"--body", input.body}, {"--eyes", input.eyes}, {"--background", input.background}})
        if (!fs::is_directory(dir, ec)) return make_error(std::string(option) + ": the folder " + quoted(dir) + " does not exist");
    OpenedInputs in;
    auto body = io::open_sequence(input.body);
    if (!body) return make_error("--body: " + body.error().reason);
    in.body = std::move(*body);
    if (!in.body.info.color || !in.body.info.color->calibration || !in.body.info.depth || !in.body.info.depth->calibration)
        return make_error("--body: " + quoted(input.body) + " needs colour and depth streams with intrinsics");
    in.colour = in.body.info.color->calibration->pinhole;
    in.depth = in.body.info.depth->calibration->pinhole;
    in.depth_to_color = in.body.info.depth_to_color.value_or(glm::dmat4(1.0));
    auto source = io::open_rgbd_source(input.body);
    if (!source) return make_error("--body: " + source.error().reason);
    in.body_depth = std::move(*source);
    auto eyes = io::open_sequence(input.eyes);
    if (!eyes) return make_error("--eyes: " + eyes.error().reason);
    if (!eyes->info.depth || !eyes->info.depth->calibration || !eyes->info.color)
        return make_error("--eyes: " + quoted(input.eyes) + " needs colour and depth streams with intrinsics");
    if (!same_camera(eyes->info.depth->calibration->pinhole, in.depth))
        return make_error("--eyes: the camera of " + quoted(input.eyes) + " (" + describe(eyes->info.depth->calibration->pinhole) +
                          ") differs from the body recording's (" + describe(in.depth) + "): an eye recording of another camera");
    auto background = depth::load_depth_background(input.background, in.depth);
    if (!background) return make_error("--background: " + background.error().reason);
    in.background = std::move(*background);
    return in;
}

// What the body recording knows of its first frame (synthetic or annotated input), so that
// evaluations can relate other recordings of the same person to the proxy space; null without.
nlohmann::json groundtruth_rest(const io::Sequence& body, size_t frame) {
    const io::FrameGroundTruth& truth = io::frame_groundtruth(body, frame);
    if (!truth.head_pose || !truth.head_pose->head_to_camera || truth.head_pose->camera != "depth") return nullptr;
    nlohmann::json rest = {{"frame", frame}, {"camera", "depth"}, {"head_to_camera", io::rigid_rows_json(*truth.head_pose->head_to_camera)}};
    auto torso = truth.extra.find("torso_pose");
    if (torso != truth.extra.end() && torso->contains("torso_to_camera") && torso->value("camera", "") == "depth")
        rest["torso_to_camera"] = (*torso)["torso_to_camera"];
    return rest;
}

nlohmann::json landmarks_json(const landmarks::LandmarkPoints& points) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& p : points) out.push_back({p.x, p.y});
    return out;
}

}  // namespace

Result<nlohmann::json> calibrate_rig(gpu::Context& context, const face::FaceModel& model, face::FaceModelGpu& model_gpu,
                                     landmarks::LandmarkDetector& detector, const CalibrationInput& input, const fs::path& out,
                                     const CalibrationParams& params, const CalibrationProgress& progress) {
    const auto started = Clock::now();
    nlohmann::json report, seconds, figures;
    auto report_progress = [&](const std::string& stage, size_t done, size_t total) {
        if (progress) progress(stage, done, total);
    };
    auto opened = open_inputs(input, out);
    if (!opened) return opened.error();
    OpenedInputs& in = *opened;
    const glm::dmat4 color_to_depth = glm::inverse(in.depth_to_color);
    graph::TransientPool pool(context);

    // Fusion.
    auto stage_start = Clock::now();
    const std::vector<int> ids = in.body_depth->frame_ids();
    // The proxy's vertex colours (the mesh baseline of rendering) where colour and depth are one
    // camera, as the studio's are; the fusion has no registration pass for other rigs.
    tsdf::FusionParams fusion = params.fusion;
    fusion.with_color = fusion.tracker.tsdf.color = same_camera(in.colour, in.depth) && in.depth_to_color == glm::dmat4(1.0);
    auto fused = tsdf::fuse_sequence(context, pool, *in.body_depth, ids, in.background, fusion,
                                     [&](size_t done, size_t total, int, double, float, uint32_t) { report_progress("fusion", done, total); });
    if (!fused) return make_error("fusion of " + quoted(input.body) + ": " + fused.error().reason);
    seconds["fusion"] = seconds_since(stage_start);
    const io::TriangleMesh& proxy = fused->mesh;
    report["fusion"] = {{"frames", ids.size()}, {"vertices", proxy.positions.size()}, {"triangles", proxy.triangles.size()},
                        {"ms_per_frame", fused->ms_per_frame}};
    std::vector<glm::dmat4> camera_from_proxy;  // depth camera of each body frame
    for (const glm::dmat4& m : fused->camera_to_first) camera_from_proxy.push_back(glm::inverse(m));

    // Eyes, right after the fusion: an eye recording of another person fails here, not after every other stage.
    stage_start = Clock::now();
    eyes::EyeCalibrationInput eye_input{.sequence = input.eyes, .proxy_mesh = &proxy, .body_camera_to_proxy = fused->camera_to_first,
                                        .body = input.body, .groundtruth = input.groundtruth};
    auto eye_calibration = eyes::calibrate_eyes(context, detector, eye_input, params.eyes,
                                                [&](const char* stage, size_t done, size_t total, const std::string&) {
                                                    report_progress(std::string("eyes ") + stage, done, total);
                                                });
    if (!eye_calibration) return make_error("eyes: " + eye_calibration.error().reason);
    seconds["eyes"] = seconds_since(stage_start);
    report["eyes"] = {{"frames", eye_calibration->camera_from_proxy.size()}, {"classes", eye_calibration->classes.size()}};

    // Landmarks of the frontal frame, lifted onto the proxy.
    stage_start = Clock::now();
    std::vector<size_t> candidates;
    for (size_t f = 0; f < in.body.frames.size(); f += size_t(std::max(1, params.landmark_stride))) candidates.push_back(f);
    auto found = facefit::find_frontal_frame(in.body, candidates, detector,
                                             [&](size_t done, size_t total, size_t, size_t) { report_progress("landmarks", done, total); });
    if (!found) return found.error();
    if (!*found)
        return make_error("no face found in " + quoted(input.body) + " (searched " + std::to_string(candidates.size()) +
                          " frames): a body-calibration recording must show the face");
    const facefit::FrontalFrame frontal = **found;
    const glm::dmat4 proxy_from_colour = fused->camera_to_first[frontal.frame] * color_to_depth;
    const facefit::LiftedLandmarks lifted = facefit::lift_landmarks(frontal.points, in.colour, proxy_from_colour, proxy);
    seconds["landmarks"] = seconds_since(stage_start);

    // Face-model fit.
    stage_start = Clock::now();
    report_progress("face_fit", 0, 0);
    facefit::FaceFitInput fit_input{.proxy = &proxy, .landmarks = lifted.points, .landmark_weights = lifted.weights};
    auto fit = facefit::fit_face_model(context, model, model_gpu, fit_input, params.fit);
    if (!fit) return make_error("face fit: " + fit.error().reason);
    seconds["face_fit"] = seconds_since(stage_start);
    report["face_fit"] = {{"frontal_frame", frontal.frame},
                          {"frontal_yaw_score", frontal.yaw_score},
                          {"landmarks_lifted", lifted.lifted},
                          {"detected_landmarks", landmarks_json(frontal.points)},
                          {"model_to_proxy", io::rigid_rows_json(fit->model_to_proxy)},
                          {"identity", fit->identity},
                          {"expression", fit->expression},
                          {"accepted_steps", fit->accepted_steps},
                          {"dense_kept", fit->dense_kept},
                          {"dense_constraints", fit->dense_constraints},
                          {"landmark_rms_mm", fit->landmark_rms_mm}};

    // Blendshape transfer.
    stage_start = Clock::now();
    report_progress("transfer", 0, 0);
    auto transferred = transfer::transfer_blendshapes(context, model, model_gpu, proxy, *fit, params.transfer);
    if (!transferred) return make_error("blendshape transfer: " + transferred.error().reason);
    seconds["transfer"] = seconds_since(stage_start);
    report["transfer"] = {{"moving_vertices", transferred->morphs.vertices.size()},
                          {"kept", transferred->kept},
                          {"region", transferred->region},
                          {"feathered", transferred->feathered}};

    // Skeleton and skinning.
    stage_start = Clock::now();
    report_progress("skeleton", 0, 0);
    auto placed = body::place_skeleton(proxy, model, fit->identity, fit->expression, fit->model_to_proxy, params.skeleton);
    if (!placed) return make_error("skeleton: " + placed.error().reason);
    seconds["skeleton"] = seconds_since(stage_start);
    stage_start = Clock::now();
    report_progress("skinning", 0, 0);
    auto skinning = body::compute_skin_weights(proxy, placed->skeleton, params.skinning);
    if (!skinning) return make_error("skinning: " + skinning.error().reason);
    seconds["skinning"] = seconds_since(stage_start);
    nlohmann::json joints;
    for (uint32_t j = 0; j < io::joint_count; ++j) {
        const glm::dvec3 p = placed->skeleton.rest_positions[j];
        joints[io::joint_names[j]] = {p.x, p.y, p.z};
    }
    report["skeleton"] = {{"joints", joints}, {"skinning_iterations", skinning->iterations}};

    // Refinement: head and torso re-tracked in every body frame.
    stage_start = Clock::now();
    auto parts = refine_part_poses(context, *in.body_depth, ids, camera_from_proxy, proxy, skinning->weights, placed->skeleton,
                                   params.refinement, [&](size_t done, size_t total) { report_progress("refinement", done, total); });
    if (!parts) return parts.error();
    seconds["refinement"] = seconds_since(stage_start);
    report["refinement"] = {{"head_triangles", parts->head_triangles}, {"torso_triangles", parts->torso_triangles}};

    // Space-time segmentation of the body frames.
    stage_start = Clock::now();
    segmentation::SegmentationSources sources{.sequence = input.body, .background = input.background,
                                              .with_groundtruth = input.groundtruth};
    sources.proxy_mesh = std::make_shared<const io::TriangleMesh>(proxy);
    for (size_t i = 0; i < ids.size(); ++i) sources.proxy_poses.push_back(io::to_tum_pose(fused->timestamps_s[i], fused->camera_to_first[i]));
    auto loaded = segmentation::load_segmentation_input(sources);
    if (!loaded) return loaded.error();
    auto segmented = segmentation::segment_sequence(context, pool, loaded->input, params.segmentation,
                                                    [&](const char* stage, size_t done, size_t total) {
                                                        report_progress(std::string("segmentation ") + stage, done, total);
                                                    });
    if (!segmented) return make_error("segmentation: " + segmented.error().reason);
    seconds["segmentation"] = seconds_since(stage_start);
    if (loaded->frame_indices.size() != ids.size()) return make_error("segmentation: frame counts differ from the fusion's");

    // The ground truth, before anything is written: an evaluation that fails leaves no rig.
    if (input.groundtruth) {
        auto truth = facefit::load_face_fit_truth(in.body, size_t(ids.front()), frontal.frame);
        if (!truth) return truth.error();
        const facefit::FaceFitErrors e =
            facefit::evaluate_face_fit(model, *fit, *truth, in.colour, glm::inverse(proxy_from_colour));
        figures["face_fit_mean_mm"] = e.face_mean_mm;
        figures["face_fit_p95_mm"] = e.face_p95_mm;
        figures["landmark_reproj_px"] = e.landmark_reproj_px;
        const transfer::TransferErrors t =
            transfer::evaluate_transfer(model, proxy, *transferred, *truth, params.transfer, {"jawOpen", "mouthSmile_L", "eyeBlink_L"});
        figures["transfer_delta_error_mm"] = t.delta_mean_mm;
        figures["transfer_coverage"] = t.coverage;
        auto true_skeleton = body::load_true_skeleton(in.body, size_t(ids.front()));
        if (!true_skeleton) return true_skeleton.error();
        const body::JointErrors j = body::joint_errors(placed->skeleton, *true_skeleton);
        figures["joint_error_mm"] = j.mean_mm;
        for (uint32_t k = 0; k < io::joint_count; ++k) figures[std::string("joint_error_") + io::joint_names[k] + "_mm"] = j.per_joint_mm[k];
        const std::vector<cv::Mat>& alpha = segmented->alpha;
        std::vector<cv::Mat> masks;
        for (const cv::Mat& a : alpha) masks.push_back(a >= 128);
        figures["segmentation_iou"] = segmentation::mean_iou(masks, loaded->truth);
        figures["segmentation_iou_per_frame_grabcut"] = segmentation::mean_iou(segmented->per_frame, loaded->truth);
        figures["flicker"] = segmentation::flicker(masks, loaded->truth);
        figures["flicker_per_frame_grabcut"] = segmentation::flicker(segmented->per_frame, loaded->truth);
        // The eye stage's own evaluation: gaze_class_accuracy, and its head poses against the truth.
        for (const auto& [key, value] : eye_calibration->evaluation.items())
            figures[key == "gaze_class_accuracy" ? key : "eyes_" + key] = value;
        auto pose_errors = evaluate_part_poses(in.body, ids, *parts, camera_from_proxy, placed->skeleton);
        if (!pose_errors) return pose_errors.error();
        figures["refined_head_deg_median"] = pose_errors->head_deg_median;
        figures["refined_head_mm_median"] = pose_errors->head_mm_median;
        figures["refined_torso_deg_median"] = pose_errors->torso_deg_median;
        figures["refined_torso_mm_median"] = pose_errors->torso_mm_median;
        figures["fused_head_deg_median"] = pose_errors->fused_head_deg_median;
        figures["fused_head_mm_median"] = pose_errors->fused_head_mm_median;
    }

    // The bundle.
    stage_start = Clock::now();
    io::RigBundleWrite bundle;
    bundle.mesh.proxy = proxy;
    bundle.mesh.morphs = transferred->morphs;
    bundle.mesh.skeleton = placed->skeleton;
    bundle.mesh.skin = skinning->weights;
    bundle.mesh.masks = transferred->masks;
    for (const auto& [name, mask] : skinning->masks) bundle.mesh.masks[name] = mask;
    std::vector<Image<uint8_t>> alphas;
    alphas.reserve(ids.size());
    for (size_t i = 0; i < ids.size(); ++i) {
        const size_t frame = size_t(ids[i]);
        io::RigKeyframe key;
        key.frame = frame;
        key.timestamp_us = in.body.frames[frame].timestamp_us;
        key.color = in.body.dir / in.body.frames[frame].color_file;
        for (uint32_t j = 0; j < io::joint_count; ++j) key.camera_from_part[j] = in.depth_to_color * parts->camera_from_part[i][j];
        bundle.keyframes.push_back(key);
        alphas.push_back(io::grey_image(segmented->alpha[i]));
    }
    for (const Image<uint8_t>& a : alphas) bundle.alphas.push_back(&a);
    const Image<glm::u8vec3> background_plate = io::rgb_image(loaded->input.background.colour);
    bundle.background = &background_plate;
    bundle.write_eyes = [&](const fs::path& dir) { return eyes::write_eye_calibration(dir, *eye_calibration, params.eyes.grid); };
    bundle.info = {{"color_camera", camera_json(in.colour)},
                   {"depth_camera", camera_json(in.depth)},
                   {"depth_to_color", io::rigid_rows_json(in.depth_to_color)},
                   {"proxy_space", "the depth camera of body frame " + std::to_string(ids.front()) + " (OpenCV axes, metres)"},
                   {"provenance", {{"body", fs::absolute(input.body).string()},
                                   {"eyes", fs::absolute(input.eyes).string()},
                                   {"background", fs::absolute(input.background).string()},
                                   {"landmarks", detector.name()}}},
                   {"stages", report},
                   {"seconds", seconds}};
    if (nlohmann::json rest = groundtruth_rest(in.body, size_t(ids.front())); !rest.is_null()) bundle.info["groundtruth_rest"] = rest;
    if (auto ok = io::write_rig_bundle(out, bundle, [&](size_t done, size_t total) { report_progress("write", done, total); }); !ok)
        return ok.error();
    seconds["write"] = seconds_since(stage_start);
    seconds["total"] = seconds_since(started);
    report["seconds"] = seconds;
    if (input.groundtruth) report["groundtruth"] = figures;
    return report;
}

}  // namespace headon::rig
