// `headon eval torso --sequence SEQDIR [--neck truth|dlib] [--json FILE] [--overlay OUT.jpg]`
// The source actor's torso tracker (issue 11, item 2; compute/body/torso_eval.h) over a sequence:
// against the studio's torso truth when there is one, else the track's own spread.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/progress.h"
#include "compute/body/torso_eval.h"
#include "engine/io/atomic_file.h"
#include "engine/util/quoted.h"

namespace headon::cli {

namespace {

void print_eval_torso_help() {
    std::puts(
        "usage: headon eval torso --sequence SEQDIR [--neck truth|dlib] [--json FILE] [--overlay OUT.jpg]\n"
        "  the torso proxy averaged from the first frames below the neck line, then tracked in every later frame\n"
        "  by projective point-to-plane ICP (paper §6.1.2); errors against the truth's torso_to_camera, relative to\n"
        "  the first tracked frame; without a torso truth, the track's rotation spread\n"
        "  --neck truth|dlib      the neck line from the truth's landmarks_2d (default) or from dlib's landmarks\n"
        "  --calibration-frames N frames averaged into the proxy (default 20)\n"
        "  --neck-gap R           the torso starts R nose-bridge-to-chin lengths below the chin (default 1)\n"
        "  --shoulder-gap R       ... and R lengths below it beside the neck (default 1: no shoulders)\n"
        "  --neck-half-width R    the neck's columns: R lengths either side of the chin (default 0.8)\n"
        "  --frames N             only the first N frames (default 0: all)\n"
        "  --photometric          add the hybrid ICP's colour term against the proxy textured with the averaged colour\n"
        "                         (registered colour only)\n"
        "  --photometric-weight W its weight λ (default 0.1)\n"
        "  --keep-head            do not clear each frame above its neck line before the ICP (for comparison)\n"
        "  --model FILE           dlib's 68-point predictor (default $HEADON_LANDMARK_MODEL or libdlib-data's)\n"
        "  --json FILE            torso_rot_median_deg, torso_trans_median_mm, lost_frames, ms_per_frame, per frame\n"
        "  --overlay OUT.jpg|png  the proxy drawn at the last frame's pose over that frame");
}

int fail(const std::string& reason) {
    std::fprintf(stderr, "headon eval torso: %s\n", reason.c_str());
    return 1;
}

}  // namespace

int run_eval_torso(Args& args) {
    if (args.flag("--help")) {
        print_eval_torso_help();
        return 0;
    }
    auto sequence = args.value("--sequence");
    auto neck = args.value("--neck");
    auto json_path = args.value("--json");
    auto overlay = args.value("--overlay");
    auto model = args.value("--model");
    body::TorsoEvalOptions options;
    options.params.proxy.calibration_frames = args.integer("--calibration-frames", 20, 1, 300);
    options.max_frames = args.integer("--frames", 0, 0, 1000000);
    options.params.proxy.shoulder_gap = args.number("--shoulder-gap", options.params.proxy.shoulder_gap, NumberRange::closed(0.0, 3.0, "chin lengths"));
    options.params.proxy.neck_half_width = args.number("--neck-half-width", options.params.proxy.neck_half_width, NumberRange::closed(0.0, 3.0, "chin lengths"));
    options.params.proxy.neck_gap = args.number("--neck-gap", options.params.proxy.neck_gap, NumberRange::closed(0.0, 3.0, "chin lengths"));
    options.params.icp.depth.bilateral_radius = args.integer("--bilateral", options.params.icp.depth.bilateral_radius, 0, 5);
    options.params.icp.icp.max_normal_angle_deg =
        float(args.number("--max-normal-angle", options.params.icp.icp.max_normal_angle_deg, NumberRange::above(0.0, 90.0, "degrees")));
    options.params.clear_frames_above_neck = !args.flag("--keep-head");
    if (args.flag("--photometric")) {
        options.use_color = true;
        options.params.icp.icp.method = icp::Method::hybrid;
    }
    options.params.icp.icp.photometric_weight =
        float(args.number("--photometric-weight", options.params.icp.icp.photometric_weight, NumberRange::above(0.0, 100.0)));
    auto gpu = open_gpu(args, "eval torso");
    if (!args.finish("eval torso")) return 2;
    if (!sequence) {
        std::fprintf(stderr, "headon eval torso: --sequence SEQDIR is required\n");
        print_eval_torso_help();
        return 2;
    }
    if (neck && *neck != "truth" && *neck != "dlib") {
        std::fprintf(stderr, "headon eval torso: --neck takes truth or dlib, not %s\n", quoted(std::filesystem::path(*neck)).c_str());
        return 2;
    }
    if (!gpu) return 1;
    options.neck = neck && *neck == "dlib" ? body::NeckSource::dlib : body::NeckSource::truth;
    if (model) options.landmark_model = *model;
    if (overlay) options.overlay = *overlay;
    Progress progress("headon eval torso", 0);
    auto eval = body::evaluate_torso(*gpu, *sequence, options, [&](size_t done, size_t total) {
        progress.set_total(total);
        progress.update(done);
    });
    progress.end_line();
    if (!eval) return fail(eval.error().reason);
    if (gpu->validation_message_count()) return fail(std::to_string(gpu->validation_message_count()) + " validation message(s)");

    nlohmann::json json = {
        {"sequence", *sequence},
        {"neck", options.neck == body::NeckSource::dlib ? "dlib" : "truth"},
        {"calibration_frames", eval->calibration_frames},
        {"tracked_frames", eval->tracked_frames},
        {"frames_without_face", eval->frames_without_face},
        {"proxy_vertices", eval->proxy_vertices},
        {"proxy_triangles", eval->proxy_triangles},
        {"proxy_pixels", eval->proxy_pixels},
        {"cut_row", eval->cut_row},
        {"lost_frames", eval->lost_frames},
        {"ms_per_frame", eval->ms_per_frame},
        {"torso_spread_rot_median_deg", eval->spread_rot_median_deg},
        {"torso_spread_rot_max_deg", eval->spread_rot_max_deg},
    };
    if (eval->has_truth) {
        json["torso_rot_median_deg"] = eval->rot_median_deg;
        json["torso_rot_max_deg"] = eval->rot_max_deg;
        json["torso_trans_median_mm"] = eval->trans_median_mm;
        json["torso_trans_max_mm"] = eval->trans_max_mm;
        json["truth_rot_max_deg"] = eval->truth_rot_max_deg;
    }
    nlohmann::json per_frame = nlohmann::json::array();
    for (const body::TorsoFrameResult& f : eval->frames) {
        nlohmann::json row = {{"frame", f.frame}, {"lost", f.lost}, {"inliers", f.inliers}, {"ms", f.ms},
                              {"rot_from_first_deg", f.rot_from_first_deg},
                              {"icp_steps", f.steps}, {"icp_rejected_steps", f.rejected_steps}};
        nlohmann::json rows = nlohmann::json::array();  // row-major, as the ground truth writes matrices
        for (int r = 0; r < 4; ++r) rows.push_back({f.camera_from_rest[0][r], f.camera_from_rest[1][r], f.camera_from_rest[2][r], f.camera_from_rest[3][r]});
        row["camera_from_rest"] = rows;
        if (f.rot_err_deg) row["rot_err_deg"] = *f.rot_err_deg, row["trans_err_mm"] = *f.trans_err_mm;
        per_frame.push_back(row);
    }
    json["per_frame"] = per_frame;
    std::printf("torso of %s: proxy from %d frames (%d pixels below row %d, %zu triangles), %d frames tracked\n",
                sequence->c_str(), eval->calibration_frames, eval->proxy_pixels, eval->cut_row, eval->proxy_triangles,
                eval->tracked_frames);
    if (eval->has_truth)
        std::printf("  rotation error median %.3f° (max %.3f°), translation median %.2f mm (max %.2f mm); the torso turned up to %.2f°\n",
                    eval->rot_median_deg, eval->rot_max_deg, eval->trans_median_mm, eval->trans_max_mm, eval->truth_rot_max_deg);
    else
        std::printf("  no torso truth: rotation since the first tracked frame median %.3f°, max %.3f°\n",
                    eval->spread_rot_median_deg, eval->spread_rot_max_deg);
    std::printf("  %d lost frames, %.1f ms per frame\n", eval->lost_frames, eval->ms_per_frame);
    if (json_path)
        if (auto ok = io::write_file_atomic(*json_path, json.dump(2) + "\n"); !ok) return fail("--json: " + ok.error().reason);
    return 0;
}

}  // namespace headon::cli
