// `headon skeleton --sequence BODY --proxy MESH.ply --fit FIT.json [--face-model FILE] [--groundtruth]
//                  [--json FILE] [--picture FILE.png]`
// One stage of the calibration, runnable alone (issue 9 item 5): the torso, neck and head joints
// placed from the face fit and the proxy's sections, skinning weights by heat diffusion and
// 1-ring smoothing, the body, neck and head masks (compute/body). The fit is what
// `headon fit-face --json` wrote for this proxy.
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/face_model_source.h"
#include "compute/body/skeleton.h"
#include "compute/body/skeleton_eval.h"
#include "compute/body/skeleton_picture.h"
#include "compute/body/skin_weights.h"
#include "compute/facefit/fit_file.h"
#include "engine/io/atomic_file.h"
#include "engine/io/image_write.h"
#include "engine/io/mesh_file.h"
#include "engine/io/sequence.h"
#include "engine/io/sequence_json.h"
#include "engine/io/tum_trajectory.h"
#include "engine/util/quoted.h"

namespace headon::cli {

namespace {

void print_skeleton_help() {
    std::puts(
        "usage: headon skeleton --sequence BODY --proxy MESH.ply --fit FIT.json [options]\n"
        "  --sequence BODY     the body-calibration sequence the proxy was fused from\n"
        "  --proxy MESH.ply    the proxy (`headon reconstruct --out MESH.ply`; its poses MESH.poses.txt beside it)\n"
        "  --fit FIT.json      the face fit of this proxy (`headon fit-face --json`)\n"
        "  --face-model FILE   the converted face model (else --ict TARBALL is converted, ~20 s)\n"
        "  --groundtruth       joint errors against the synthetic studio's skeleton (docs/accuracy.md)\n"
        "  --json FILE         joints, measurements, weight statistics and, with --groundtruth, joint_error_mm\n"
        "  --picture FILE.png  the weights in false colour (torso red, neck green, head blue) over the frontal\n"
        "                      frame, the joints white, the true joints (with --groundtruth) as yellow rings");
}

nlohmann::json point_json(const glm::dvec3& p) { return {p.x, p.y, p.z}; }

}  // namespace

int run_skeleton(Args& args) {
    if (args.flag("--help")) {
        print_skeleton_help();
        return 0;
    }
    auto sequence_dir = args.value("--sequence");
    auto proxy_path = args.value("--proxy");
    auto fit_path = args.value("--fit");
    auto face_model_path = args.value("--face-model");
    const std::filesystem::path ict =
        args.value("--ict").value_or(std::string(HEADON_SHARED_DIR) + "/assets/ict-facekit.tar.xz");
    auto json_path = args.value("--json");
    auto picture_path = args.value("--picture");
    const bool groundtruth = args.flag("--groundtruth");
    if (!args.finish("skeleton")) return 2;
    if (!sequence_dir || !proxy_path || !fit_path) {
        std::fprintf(stderr, "headon skeleton: --sequence BODY, --proxy MESH.ply and --fit FIT.json are required\n");
        print_skeleton_help();
        return 2;
    }
    auto fail = [](const std::string& reason) {
        std::fprintf(stderr, "headon skeleton: %s\n", reason.c_str());
        return 1;
    };
    auto seconds_since = [](std::chrono::steady_clock::time_point t) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
    const auto start = std::chrono::steady_clock::now();

    auto sequence = io::open_sequence(*sequence_dir);
    if (!sequence) return fail(sequence.error().reason);
    auto proxy = io::read_ply(*proxy_path);
    if (!proxy) return fail(proxy.error().reason);
    const std::filesystem::path poses_path = std::filesystem::path(*proxy_path).replace_extension(".poses.txt");
    auto poses = io::read_tum_trajectory(poses_path);
    if (!poses) return fail(poses.error().reason);
    auto model = load_or_convert_face_model(face_model_path, ict, "skeleton");
    if (!model) return fail(model.error().reason);
    auto fit_file = facefit::read_face_fit(*fit_path, *model);
    if (!fit_file) return fail(fit_file.error().reason);
    if (!fit_file->frontal_frame) return fail("face fit " + quoted(std::filesystem::path(*fit_path)) + " has no 'frontal_frame'");
    const facefit::FaceFitResult* fit = &fit_file->fit;
    const size_t frontal_frame = *fit_file->frontal_frame;
    if (frontal_frame >= sequence->frames.size())
        return fail(quoted(std::filesystem::path(*fit_path)) + " names frontal frame " + std::to_string(frontal_frame) +
                    ", beyond the " + std::to_string(sequence->frames.size()) + " frames of " +
                    headon::quoted(std::filesystem::path(*sequence_dir)));
    // Pose k (the depth camera's, the proxy's frame) belongs to the sequence frame with its timestamp.
    std::vector<std::optional<glm::dmat4>> proxy_from_camera(sequence->frames.size());
    const auto matched = io::poses_at_times(*poses, io::frame_times_us(*sequence));
    for (size_t f = 0; f < matched.size(); ++f)
        if (matched[f]) proxy_from_camera[f] = io::to_matrix(*matched[f]);
    size_t proxy_frame = sequence->frames.size();
    for (size_t f = 0; f < proxy_from_camera.size() && proxy_frame == sequence->frames.size(); ++f)
        if (proxy_from_camera[f]) proxy_frame = f;
    if (proxy_frame == sequence->frames.size())
        return fail(quoted(poses_path) + " has no pose at a timestamp of " + headon::quoted(std::filesystem::path(*sequence_dir)) +
                    ": the proxy was fused from another sequence");

    const auto place_start = std::chrono::steady_clock::now();
    auto placed = body::place_skeleton(*proxy, *model, fit->identity, fit->expression, fit->model_to_proxy);
    if (!placed) return fail(placed.error().reason);
    const double place_s = seconds_since(place_start);
    const auto skin_start = std::chrono::steady_clock::now();
    auto skinning = body::compute_skin_weights(*proxy, placed->skeleton);
    if (!skinning) return fail(skinning.error().reason);
    const double skin_s = seconds_since(skin_start);

    const body::SkeletonMeasures& m = placed->measures;
    std::printf("skeleton: chin %.1f mm, crown %.1f, mouth %.1f; neck %.1f mm wide at %.1f, shoulders %.1f at %.1f; "
                "neck base at %.1f, chest at %.1f (head frame, y down)\n",
                1000 * m.chin, 1000 * m.crown, 1000 * m.mouth, 1000 * m.neck_width, 1000 * m.neck_level,
                1000 * m.shoulder_width, 1000 * m.shoulder_level, 1000 * m.neck_base_level, 1000 * m.torso_level);
    nlohmann::json joints = nlohmann::json::object();
    for (uint32_t j = 0; j < io::joint_count; ++j) {
        const glm::dvec3 p = placed->skeleton.rest_positions[j];
        joints[io::joint_names[j]] = point_json(p);
        std::printf("  %-5s (%8.4f, %8.4f, %8.4f) m, proxy space\n", io::joint_names[j], p.x, p.y, p.z);
    }
    std::array<double, io::joint_count> part_share{};
    for (const glm::vec3& w : skinning->weights)
        for (uint32_t j = 0; j < io::joint_count; ++j) part_share[j] += double(w[int(j)]) / double(skinning->weights.size());
    std::printf("skinning: %zu vertices, heat diffusion %u CG iterations, %u triangles refused by OpenMesh; weight "
                "shares torso %.3f, neck %.3f, head %.3f; %.2f s\n",
                skinning->weights.size(), skinning->iterations, skinning->refused_triangles, part_share[0], part_share[1],
                part_share[2], skin_s);

    nlohmann::json json = {
        {"joints", joints},
        {"skinned_vertices", skinning->weights.size()},
        {"measures_m", {{"crown", m.crown}, {"chin", m.chin}, {"mouth", m.mouth}, {"neck_level", m.neck_level},
                        {"neck_width", m.neck_width}, {"shoulder_level", m.shoulder_level},
                        {"shoulder_width", m.shoulder_width}, {"neck_base_level", m.neck_base_level},
                        {"torso_level", m.torso_level}}},
        {"skinning", {{"vertices", skinning->weights.size()}, {"cg_iterations", skinning->iterations},
                      {"refused_triangles", skinning->refused_triangles},
                      {"weight_share", {part_share[0], part_share[1], part_share[2]}}}},
        {"seconds", {{"placement", place_s}, {"skinning", skin_s}, {"total", 0.0}}}};
    std::optional<io::Skeleton> truth;
    if (groundtruth) {
        auto loaded = body::load_true_skeleton(*sequence, proxy_frame);
        if (!loaded) return fail(loaded.error().reason);
        truth = *loaded;
        const body::JointErrors e = body::joint_errors(placed->skeleton, *truth);
        std::printf("ground truth: joint error torso %.1f mm, neck %.1f mm, head %.1f mm, mean %.1f mm\n",
                    e.per_joint_mm[0], e.per_joint_mm[1], e.per_joint_mm[2], e.mean_mm);
        json["joint_error_mm"] = e.mean_mm;
        for (uint32_t j = 0; j < io::joint_count; ++j)
            json["joint_error_per_joint_mm"][io::joint_names[j]] = e.per_joint_mm[j];
        nlohmann::json true_joints = nlohmann::json::object();
        for (uint32_t j = 0; j < io::joint_count; ++j) true_joints[io::joint_names[j]] = point_json(truth->rest_positions[j]);
        json["true_joints"] = true_joints;
    }
    if (picture_path) {
        if (!sequence->info.color || !sequence->info.color->calibration || !proxy_from_camera[frontal_frame])
            return fail("--picture: the frontal frame " + std::to_string(frontal_frame) +
                        " has no proxy pose or the sequence no calibrated colour stream");
        glm::dmat4 color_to_depth(1.0);
        if (sequence->info.depth_to_color) color_to_depth = glm::inverse(*sequence->info.depth_to_color);
        auto frame = io::read_frame(*sequence, frontal_frame, {.color = true, .depth = false});
        if (!frame) return fail(frame.error().reason);
        const glm::dmat4 camera_from_proxy = glm::inverse(*proxy_from_camera[frontal_frame] * color_to_depth);
        if (auto ok = io::write_png_rgb(*picture_path, body::skeleton_picture(frame->color, *proxy, skinning->weights,
                                                                              placed->skeleton, truth,
                                                                              sequence->info.color->calibration->pinhole,
                                                                              camera_from_proxy));
            !ok)
            return fail(ok.error().reason);
    }
    json["seconds"]["total"] = seconds_since(start);
    if (json_path)
        if (auto ok = io::write_file_atomic(*json_path, json.dump(2) + "\n"); !ok) return fail(ok.error().reason);
    return 0;
}

}  // namespace headon::cli
