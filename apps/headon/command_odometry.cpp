// `headon odometry --sequence DIR [--first N] [--last M] [--method point-to-plane|hybrid]
//                  [--mode frame-to-frame|keyframe|frame-to-model [--voxel M]] [--json FILE]
//                  [--trajectory OUT.txt]`
// Runs the GPU odometry over a recorded RGB-D sequence (a sequence folder with sequence.json, or
// the 7-Scenes layout: engine/io/rgbd_source.h) and scores it against the ground-truth poses.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/progress.h"
#include "compute/eval/trajectory_metrics.h"
#include "compute/icp/odometry.h"
#include "compute/tsdf/model_tracker.h"
#include "engine/io/atomic_file.h"
#include "engine/io/rgbd_source.h"
#include "engine/io/tum_trajectory.h"
#include "engine/util/statistics.h"

namespace headon::cli {

namespace {

// Frame ids: 7-Scenes and sequence folders number frames from 0; ten million is days at 30 Hz.
constexpr int k_max_frame_id = 10'000'000;

void print_odometry_help() {
    std::puts(
        "usage: headon odometry --sequence DIR [options]\n"
        "  --sequence DIR        a sequence folder (DIR/sequence.json, docs/formats.md), or the 7-Scenes\n"
        "                        layout: DIR/frames/frame-NNNNNN.{depth.png,color.jpg,pose.txt}\n"
        "  --first N --last M    frame ids to use, 0 .. 10000000 (default: all)\n"
        "  --method M            point-to-plane (default) or hybrid (adds the photometric term)\n"
        "  --mode M              frame-to-frame (default), keyframe, or frame-to-model (ICP against the\n"
        "                        TSDF model ray-cast at the previous pose, then fusion; point-to-plane)\n"
        "  --voxel M             frame-to-model: TSDF voxel size in metres, 0.0005 .. 0.1 (default 0.01)\n"
        "  --max-blocks N        frame-to-model: TSDF capacity in 8³-voxel blocks, 16 .. 32768 (default 32768)\n"
        "  --json FILE           write frames, ate_rmse_m, rpe_trans_m, rpe_rot_deg, ms_per_frame\n"
        "  --trajectory FILE     write the estimated trajectory (TUM format; the sequence's timestamps,\n"
        "                        7-Scenes: frame id / 30 Hz)\n"
        "  --bilateral-radius R  depth filter window (2R+1)², 0 .. 8, 0 = no smoothing (default 0, see\n"
        "                        docs/accuracy.md)\n"
        "  --device D --validation");
}

}  // namespace

int run_odometry(Args& args) {
    if (args.flag("--help")) {
        print_odometry_help();
        return 0;
    }
    auto sequence_dir = args.value("--sequence");
    int first = args.integer("--first", -1, 0, k_max_frame_id);
    int last = args.integer("--last", -1, 0, k_max_frame_id);
    std::string method = args.value("--method").value_or("point-to-plane");
    std::string mode = args.value("--mode").value_or("frame-to-frame");
    auto json_path = args.value("--json");
    auto trajectory_path = args.value("--trajectory");
    icp::OdometryParams params;
    params.depth.bilateral_radius = args.integer("--bilateral-radius", params.depth.bilateral_radius, 0, 8);
    const double voxel = args.number("--voxel", 0.01, NumberRange::closed(0.0005, 0.1, "m"));
    const int max_blocks = args.integer("--max-blocks", 32768, 16, int(tsdf::k_max_blocks));
    bool frame_to_model = false;
    auto gpu = open_gpu(args, "odometry");
    if (!args.finish("odometry")) return 2;
    if (!sequence_dir) {
        std::fprintf(stderr, "headon odometry: --sequence DIR is required\n");
        print_odometry_help();
        return 2;
    }
    if (method == "point-to-plane") params.icp.method = icp::Method::point_to_plane;
    else if (method == "hybrid") params.icp.method = icp::Method::hybrid;
    else {
        std::fprintf(stderr, "headon odometry: unknown --method '%s' (point-to-plane or hybrid)\n", method.c_str());
        return 2;
    }
    if (mode == "frame-to-frame") params.mode = icp::ReferenceMode::frame_to_frame;
    else if (mode == "keyframe") params.mode = icp::ReferenceMode::keyframe;
    else if (mode == "frame-to-model") frame_to_model = true;
    else {
        std::fprintf(stderr, "headon odometry: unknown --mode '%s' (frame-to-frame, keyframe or frame-to-model)\n", mode.c_str());
        return 2;
    }
    if (!gpu) return 1;

    auto source = io::open_rgbd_source(*sequence_dir);
    if (!source) {
        std::fprintf(stderr, "headon odometry: %s\n", source.error().reason.c_str());
        return 1;
    }
    std::vector<int> ids;
    for (int id : (*source)->frame_ids())
        if ((first < 0 || id >= first) && (last < 0 || id <= last)) ids.push_back(id);
    if (ids.size() < 2) {
        std::fprintf(stderr, "headon odometry: frames %d..%d of %s give %zu frame(s); at least 2 are needed\n", first,
                     last, sequence_dir->c_str(), ids.size());
        return 1;
    }
    if (first >= 0 && ids.front() != first) {
        std::fprintf(stderr, "headon odometry: frame %d is missing: %s\n", first,
                     (*source)->frame_location(first).c_str());
        return 1;
    }
    for (size_t i = 1; i < ids.size(); ++i) {
        if (ids[i] != ids[i - 1] + 1) {
            std::fprintf(stderr, "headon odometry: frame %d is missing: %s\n", ids[i - 1] + 1,
                         (*source)->frame_location(ids[i - 1] + 1).c_str());
            return 1;
        }
    }

    const bool with_color = params.icp.method == icp::Method::hybrid;
    std::vector<glm::dmat4> estimated, groundtruth;
    std::vector<double> frame_ms, timestamps;
    std::unique_ptr<icp::RgbdOdometry> odometry;
    std::unique_ptr<tsdf::ModelTracker> tracker;
    bool have_groundtruth = true;
    Progress progress("headon odometry: frame", ids.size());
    for (size_t i = 0; i < ids.size(); ++i) {
        auto frame = (*source)->load(ids[i], with_color);
        if (!frame) {
            progress.end_line();
            std::fprintf(stderr, "headon odometry: %s\n", frame.error().reason.c_str());
            return 1;
        }
        timestamps.push_back(frame->timestamp_s);
        if (frame->camera_to_world) groundtruth.push_back(*frame->camera_to_world);
        else have_groundtruth = false;
        if (frame_to_model && !tracker) {
            tsdf::ModelTrackerParams tracker_params{.depth = params.depth, .icp = params.icp};
            tracker_params.tsdf.voxel_size_m = float(voxel);
            tracker_params.tsdf.max_blocks = uint32_t(std::max(max_blocks, 0));
            auto created = tsdf::ModelTracker::create(*gpu, (*source)->intrinsics(), tracker_params, with_color,
                                                      frame->camera_to_world.value_or(glm::dmat4(1.0)));
            if (!created) {
                std::fprintf(stderr, "headon odometry: %s\n", created.error().reason.c_str());
                return 1;
            }
            tracker = std::move(*created);
        }
        if (!frame_to_model && !odometry) {
            glm::dmat4 origin = frame->camera_to_world.value_or(glm::dmat4(1.0));
            auto created = icp::RgbdOdometry::create(*gpu, (*source)->intrinsics(), params, with_color, origin);
            if (!created) {
                std::fprintf(stderr, "headon odometry: %s\n", created.error().reason.c_str());
                return 1;
            }
            odometry = std::move(*created);
        }
        auto step = frame_to_model ? tracker->track(frame->depth_mm, nullptr)
                                   : odometry->track(frame->depth_mm, with_color ? &frame->color : nullptr);
        if (!step) {
            progress.end_line();
            std::fprintf(stderr, "headon odometry: frame %d: %s\n", ids[i], step.error().reason.c_str());
            return 1;
        }
        estimated.push_back(step->camera_to_world);
        if (i > 0) frame_ms.push_back(step->wall_ms);
        progress.update(i + 1, "(%d), %.1f ms, %.0f inliers", ids[i], step->wall_ms, step->inliers);
    }
    if (gpu->validation_message_count()) {
        std::fprintf(stderr, "headon odometry: %u validation message(s)\n", gpu->validation_message_count());
        return 1;
    }

    double ms_per_frame = median(frame_ms);
    eval::TrajectoryErrors errors;
    if (have_groundtruth) errors = eval::evaluate_trajectory(estimated, groundtruth);
    std::printf("sequence      %s (frames %d..%d)\n", sequence_dir->c_str(), ids.front(), ids.back());
    std::printf("method        %s, %s, on %s\n", method.c_str(), mode.c_str(), gpu->info().name.c_str());
    std::printf("frames        %zu\n", ids.size());
    if (have_groundtruth) {
        std::printf("ATE RMSE      %.4f m (TUM: after rigid alignment to ground truth)\n", errors.ate_rmse_m);
        std::printf("unaligned     %.4f m (position RMSE from the ground-truth first pose, no alignment)\n",
                    errors.unaligned_rmse_m);
        std::printf("RPE trans     %.4f m (RMSE, 1 frame)\n", errors.rpe_trans_m);
        std::printf("RPE rot       %.4f deg (RMSE, 1 frame)\n", errors.rpe_rot_deg);
    } else {
        std::printf("ground truth  none (pose files missing): no errors reported\n");
    }
    std::printf("ms per frame  %.2f (median wall time: upload, preprocessing, alignment, readback)\n", ms_per_frame);

    if (trajectory_path) {
        std::vector<io::TumPose> poses;
        for (size_t i = 0; i < estimated.size(); ++i)
            poses.push_back(io::to_tum_pose(timestamps[i], estimated[i]));
        if (auto ok = io::write_tum_trajectory(*trajectory_path, poses); !ok) {
            std::fprintf(stderr, "headon odometry: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    if (json_path) {
        auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
        nlohmann::json out = {{"sequence", *sequence_dir},
                              {"method", method},
                              {"mode", mode},
                              {"device", gpu->info().name},
                              {"frames", int(ids.size())},
                              {"ate_rmse_m", have_groundtruth ? number(errors.ate_rmse_m) : nullptr},
                              {"unaligned_rmse_m", have_groundtruth ? number(errors.unaligned_rmse_m) : nullptr},
                              {"rpe_trans_m", have_groundtruth ? number(errors.rpe_trans_m) : nullptr},
                              {"rpe_rot_deg", have_groundtruth ? number(errors.rpe_rot_deg) : nullptr},
                              {"ms_per_frame", ms_per_frame}};
        if (auto ok = io::write_file_atomic(*json_path, out.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon odometry: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    return 0;
}

}  // namespace headon::cli
