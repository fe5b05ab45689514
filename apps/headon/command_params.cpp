// `headon params --groundtruth SEQDIR --rig RIGDIR --out FILE.jsonl [--rest-groundtruth BODYDIR]`
// The studio's ground truth of a sequence as render parameters on the rig's skeleton
// (compute/vbr/groundtruth_params.h), and how far the rig's chain is from reproducing the head.
#include <cstdio>
#include <fstream>

#include "apps/headon/commands.h"
#include "compute/vbr/groundtruth_params.h"
#include "engine/io/rig_bundle.h"
#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"
#include "engine/util/statistics.h"

namespace headon::cli {

int run_params(Args& args) {
    const bool help = args.flag("--help");
    auto seq_dir = args.value("--groundtruth"), rig_dir = args.value("--rig"), out = args.value("--out");
    auto rest_dir = args.value("--rest-groundtruth");
    if (!args.finish("params")) return 2;
    if (help || !seq_dir || !rig_dir || !out) {
        std::puts("usage: headon params --groundtruth SEQDIR --rig RIGDIR --out FILE.jsonl [--rest-groundtruth BODYDIR]\n"
                  "  the studio's truth of SEQDIR as render parameters (docs/formats.md \"Render parameters\");\n"
                  "  the rest pose is rig.json's groundtruth_rest, or frame 0 of BODYDIR's truth (older rigs)");
        return help ? 0 : 2;
    }
    const auto fail = [](const std::string& reason) { return std::fprintf(stderr, "headon params: %s\n", reason.c_str()), 1; };
    auto rig = io::open_rig_bundle(*rig_dir);
    if (!rig) return fail(rig.error().reason);
    auto seq = io::open_sequence(*seq_dir, {.check_image_headers = false});
    if (!seq) return fail(seq.error().reason);
    // The rest: body frame 0's truth, in rig.json or read from the body sequence.
    nlohmann::json rest;
    std::filesystem::path rest_file = rig->dir / "rig.json";
    if (rest_dir) {
        auto body = io::open_sequence(*rest_dir, {.check_image_headers = false});
        if (!body) return fail(body.error().reason);
        rest_file = body->dir / body->groundtruth_file;
        const io::FrameGroundTruth& gt = io::frame_groundtruth(*body, 0);
        if (!gt.head_pose || !gt.head_pose->head_to_camera || !gt.extra.contains("torso_pose"))
            return fail(quoted(rest_file) + ": frame 0 has no head_pose.head_to_camera and torso_pose");
        rest = {{"head_to_camera", io::rigid_rows_json(*gt.head_pose->head_to_camera)},
                {"torso_to_camera", gt.extra["torso_pose"].value("torso_to_camera", nlohmann::json())}};
    } else if (rig->info.contains("groundtruth_rest") && rig->info["groundtruth_rest"].is_object()) {
        rest = rig->info["groundtruth_rest"];
        if (rest.value("camera", "depth") != "depth") return fail(quoted(rest_file) + ": 'groundtruth_rest' is not in the depth camera");
    } else {
        return fail(quoted(rest_file) + " has no 'groundtruth_rest' (a rig not calibrated from the studio, or by an older "
                    "headon calibrate): give --rest-groundtruth BODYDIR");
    }
    auto rest_head = io::parse_rigid_rows(rest.value("head_to_camera", nlohmann::json()), rest_file, "groundtruth_rest.head_to_camera");
    if (!rest_head) return fail(rest_head.error().reason);
    auto rest_torso = io::parse_rigid_rows(rest.value("torso_to_camera", nlohmann::json()), rest_file, "groundtruth_rest.torso_to_camera");
    if (!rest_torso) return fail(rest_torso.error().reason);
    // Free gaze (performance) goes to the nearest of the rig's gaze classes.
    vbr::GroundTruthParamsOptions options;
    const nlohmann::json eyes = nlohmann::json::parse(std::ifstream(rig->eyes_dir / "eyes.json"), nullptr, false);
    if (eyes.is_object() && eyes.contains("classes") && eyes["classes"].is_array())
        for (const nlohmann::json& c : eyes["classes"])
            if (c.is_object() && !c.value("closed", true))
                options.gaze_classes.push_back({c.value("id", 0), c.value("yaw_deg", 0.0), c.value("pitch_deg", 0.0)});
    vbr::GroundTruthParamsReport report;
    auto params = vbr::params_from_groundtruth(*seq, rig->mesh.skeleton, *rest_head, *rest_torso,
                                               rig->mesh.morphs.target_count(), options, &report);
    if (!params) return fail(params.error().reason);
    if (auto written = vbr::write_render_params(*out, *params); !written) return fail(written.error().reason);
    std::vector<double> mm;
    for (double r : report.head_residual_m) mm.push_back(1000.0 * r);
    std::printf("params: %zu frames → %s; head translation the rig's chain cannot reach: mean %.3f mm, median %.3f, max %.3f\n",
                params->size(), quoted(std::filesystem::path(*out)).c_str(), mean(mm), median(mm), quantile(mm, 1.0));
    return 0;
}

}  // namespace headon::cli
