// `headon bench [--json FILE] [--sequence DIR] [--frames N] [--no-open3d]`: per-pass GPU times
// (median over the frames) of depth preprocessing and ICP on real 640×480 Kinect frames and, in
// the same run and on the same frames, the same work done by peers — OpenCV's bilateralFilter and
// pyrDown, and Open3D 0.20's multi-scale RGB-D odometry (PointToPlane and Hybrid) — as ratios.
// A benchmark, not a test: on lavapipe only the ratios mean anything.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "compute/depth/depth_upload.h"
#include "compute/icp/odometry.h"
#include "engine/io/atomic_file.h"
#include "engine/io/seven_scenes.h"
#include "engine/util/statistics.h"

namespace headon::cli {

namespace {

struct Peer {
    std::string name;
    double ours_ms, peer_ms;
};

struct MethodRun {
    std::map<std::string, std::vector<double>> pass_ms;  // per pass name, one sample per frame
    std::vector<std::string> pass_order;
    std::vector<double> gpu_ms, wall_ms;
};

Result<MethodRun> run_method(gpu::Context& gpu, const io::SevenScenesSequence& sequence,
                             const std::vector<io::RgbdFrame>& frames, icp::Method method) {
    icp::OdometryParams params;
    params.icp.method = method;
    const bool color = method == icp::Method::hybrid;
    auto odometry = icp::RgbdOdometry::create(gpu, sequence.intrinsics, params, color);
    if (!odometry) return odometry.error();
    MethodRun run;
    for (size_t i = 0; i < frames.size(); ++i) {
        auto step = (*odometry)->track(frames[i].depth, color ? &frames[i].color : nullptr);
        if (!step) return step.error();
        if (i < 2) continue;  // the first frame has no alignment; the second warms caches up
        double gpu_total = 0;
        for (const auto& p : step->profile.passes) {
            if (!run.pass_ms.count(p.name)) run.pass_order.push_back(p.name);
            run.pass_ms[p.name].push_back(p.ms);
            gpu_total += p.ms;
        }
        run.gpu_ms.push_back(gpu_total);
        run.wall_ms.push_back(step->wall_ms);
    }
    return run;
}

// OpenCV on the same frames: the bilateral filter with our window and sigmas, and pyrDown to two
// coarser levels, on float metres.
std::pair<double, double> opencv_depth_ms(const std::vector<io::RgbdFrame>& frames, const depth::DepthParams& p) {
    std::vector<double> bilateral, pyramid;
    for (const auto& f : frames) {
        cv::Mat raw(f.depth.height, f.depth.width, CV_16UC1, const_cast<uint16_t*>(f.depth.pixels.data()));
        cv::Mat metres;
        raw.convertTo(metres, CV_32F, p.depth_scale);
        cv::Mat filtered, l1, l2;
        auto t0 = std::chrono::steady_clock::now();
        cv::bilateralFilter(metres, filtered, 2 * p.bilateral_radius + 1, p.sigma_depth_m, p.sigma_space_px);
        auto t1 = std::chrono::steady_clock::now();
        cv::pyrDown(filtered, l1);
        cv::pyrDown(l1, l2);
        auto t2 = std::chrono::steady_clock::now();
        bilateral.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        pyramid.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
    return {median(bilateral), median(pyramid)};
}

// Our bilateral filter and two downsampling levels with the stage's default parameters (not the
// odometry's, which skips smoothing), timed by GPU timestamps on each frame.
Result<std::pair<double, double>> our_depth_ms(gpu::Context& gpu, const io::SevenScenesSequence& sequence,
                                               const std::vector<io::RgbdFrame>& frames, const depth::DepthParams& p) {
    graph::TransientPool pool(gpu);
    std::vector<double> filter, pyramid;
    for (size_t i = 0; i < frames.size(); ++i) {
        graph::FrameGraph g(&gpu, &pool);
        std::vector<uint32_t> raw = depth::pack_depth(frames[i].depth);
        const Intrinsics& k = sequence.intrinsics;
        auto filtered = depth::add_filter(g, g.upload_new_buffer("bench.raw", raw.data(), raw.size() * 4), k, p);
        auto l1 = depth::add_downsample(g, filtered, k, 1, p);
        auto l2 = depth::add_downsample(g, l1, k.at_level(1), 2, p);
        g.add_readback("bench.readback", l2, [](const std::byte*, size_t) {});
        if (auto ok = g.compile(); !ok) return ok.error();
        if (auto ok = g.execute(); !ok) return ok.error();
        if (i < 2) continue;
        filter.push_back(g.profile().stage_ms("depth.filter"));
        pyramid.push_back(g.profile().stage_ms("depth.downsample"));
    }
    return std::pair{median(filter), median(pyramid)};
}

// Runs apps/bench/open3d_odometry_peer.py in its venv; null when Open3D cannot be had.
nlohmann::json run_open3d(const std::filesystem::path& sequence, int frames) {
    const std::string source = HEADON_SOURCE_DIR;
    const std::string venv = std::getenv("HEADON_PEER_VENV") ? std::getenv("HEADON_PEER_VENV") : source + "/.venv-bench";
    std::string setup = "HEADON_PEER_VENV='" + venv + "' bash '" + source + "/apps/bench/setup_peer_venv.sh' >&2";
    if (std::system(setup.c_str()) != 0) {
        std::fprintf(stderr, "headon bench: Open3D peer skipped: setting up its venv failed (see above)\n");
        return nullptr;
    }
    std::filesystem::path out = std::filesystem::temp_directory_path() / ("headon-bench-open3d-" + std::to_string(getpid()) + ".json");
    std::string cmd = "'" + venv + "/bin/python' '" + source + "/apps/bench/open3d_odometry_peer.py' --sequence '" +
                      sequence.string() + "' --first 0 --last " + std::to_string(frames - 1) +
                      " --method both --json '" + out.string() + "' >&2";
    std::fprintf(stderr, "headon bench: running Open3D on the same %d frames\n", frames);
    if (std::system(cmd.c_str()) != 0) {
        std::fprintf(stderr, "headon bench: Open3D peer failed (see above)\n");
        return nullptr;
    }
    std::ifstream in(out);
    nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
    std::filesystem::remove(out);
    return report.is_discarded() ? nlohmann::json(nullptr) : report;
}

void print_bench_help() {
    std::puts(
        "usage: headon bench [--tsdf | --synth | --capture | --render | --poisson | --reenact] [options]   (docs/performance.md)\n"
        "\n"
        "headon bench [--sequence DIR] [--frames N] [--no-open3d] [--json FILE]\n"
        "  per-pass GPU times of depth preprocessing and ICP odometry on real Kinect frames, against\n"
        "  OpenCV and Open3D on the same frames\n"
        "  --sequence DIR   a 7-Scenes folder (default ../shared/data/rgbd/7scenes_redkitchen)\n"
        "  --frames N       frames to time, 22 .. 100000 (default 32; the first two are not timed)\n"
        "  --no-open3d      skip the Open3D peer (its venv is set up on first use)\n"
        "\n"
        "headon bench --tsdf [--sequence DIR] [--frames N] [--voxel M] [--max-depth M] [--no-open3d] [--json FILE]\n"
        "  TSDF integration and mesh extraction against Open3D's ScalableTSDFVolume\n"
        "  --sequence DIR   a sequence folder or the 7-Scenes layout (default: as above)\n"
        "  --frames N       1 .. 100000 (default 100)\n"
        "  --voxel M        voxel size in metres, 0.0005 .. 0.1 (default 0.004)\n"
        "  --max-depth M    depth cut in metres, above the 0.1 m near cut and at most 20 (default 1.5)\n"
        "\n"
        "headon bench --synth [--frames N] [--face-model FILE | --ict TARBALL] [--out DIR] [--json FILE]\n"
        "  the time to write the body-calibration sequence with its ground truth\n"
        "  --frames N       1 .. 100000 (default 300)\n"
        "  --out DIR        keep the sequence there (default: a temporary folder, removed)\n"
        "\n"
        "headon bench --render --rig RIGDIR --groundtruth SEQDIR [--frames N] [--json FILE]\n"
        "  video-based rendering per pass against OpenCV (pyrDown/pyrUp push-pull, remap, blend) on the same fields\n"
        "headon bench --poisson [--frames N] [--seed S] [--json FILE]\n"
        "  Poisson blend of a mouth- and an eye-sized region of 640x480, cold and warm, against OpenCV's seamlessClone\n"
        "  --frames N       3 .. 100000 (default 12; the first is not timed)\n"
        "headon bench --reenact --rig RIGDIR --source SEQDIR [--frames N] [reenact's options]\n"
        "  the paper's Table 1: face and body tracking, transfer, synthesis, compositing, total, FPS, latency\n"
        "headon bench --capture [--sequence DIR] [--frames N] [--queue N] [--json FILE]\n"
        "  capture → GPU upload latency, 640x480 RGB-D played at 30 Hz (docs/capture.md)\n"
        "  --frames N       timed frames, 20 .. 100000 (default 300)\n"
        "  --queue N        latest-frame queue capacity, 1 .. 64 (default 2)\n"
        "\n"
        "every mode: --json FILE (the figures), --device INDEX|NAME, --validation");
}

}  // namespace

int run_bench(Args& args) {
    if (args.flag("--help")) {
        print_bench_help();
        return 0;
    }
    if (args.flag("--capture")) return run_bench_capture(args);  // bench_capture.cpp
    if (args.flag("--synth")) return run_bench_synth(args);  // bench_synth.cpp
    if (args.flag("--tsdf")) return run_bench_tsdf(args);  // bench_tsdf.cpp
    if (args.flag("--render")) return run_bench_render(args);  // bench_render.cpp
    if (args.flag("--poisson")) return run_bench_poisson(args);  // bench_poisson.cpp
    if (args.flag("--reenact")) return run_bench_reenact(args);  // bench_reenact.cpp
    auto json_path = args.value("--json");
    std::filesystem::path sequence_dir =
        args.value("--sequence").value_or(std::string(HEADON_SHARED_DIR) + "/data/rgbd/7scenes_redkitchen");
    // At least 22: medians over ≥ 20 timed frames (the first two are not timed).
    int frame_count = args.integer("--frames", 32, 22, 100'000);
    bool skip_open3d = args.flag("--no-open3d");
    auto gpu = open_gpu(args, "bench");
    if (!args.finish("bench")) return 2;
    if (!gpu) return 1;
    auto sequence = io::open_seven_scenes(sequence_dir);
    if (!sequence) {
        std::fprintf(stderr, "headon bench: %s\n", sequence.error().reason.c_str());
        return 1;
    }
    if (int(sequence->frame_ids.size()) < frame_count) {
        std::fprintf(stderr, "headon bench: %s has %zu frames, %d requested\n", sequence_dir.c_str(),
                     sequence->frame_ids.size(), frame_count);
        return 1;
    }
    std::vector<io::RgbdFrame> frames;
    for (int i = 0; i < frame_count; ++i) {
        auto frame = io::load_frame(*sequence, sequence->frame_ids[size_t(i)], true);
        if (!frame) {
            std::fprintf(stderr, "headon bench: %s\n", frame.error().reason.c_str());
            return 1;
        }
        frames.push_back(std::move(*frame));
    }

    std::fprintf(stderr, "headon bench: %d frames of %s on %s\n", frame_count, sequence_dir.c_str(),
                 gpu->info().name.c_str());
    nlohmann::json out;
    out["device"] = gpu->info().name;
    out["frames"] = frame_count;
    out["passes"] = nlohmann::json::array();
    out["peers"] = nlohmann::json::array();
    std::vector<Peer> peers;
    std::map<icp::Method, MethodRun> runs;
    for (icp::Method method : {icp::Method::point_to_plane, icp::Method::hybrid}) {
        auto run = run_method(*gpu, *sequence, frames, method);
        if (!run) {
            std::fprintf(stderr, "headon bench: %s\n", run.error().reason.c_str());
            return 1;
        }
        runs[method] = std::move(*run);
    }

    const char* method_names[] = {"point_to_plane", "hybrid"};
    for (icp::Method method : {icp::Method::point_to_plane, icp::Method::hybrid}) {
        const MethodRun& run = runs[method];
        const char* mname = method_names[int(method)];
        std::printf("\n%s: per-pass GPU time, median over %zu frames (ms)\n", mname, run.gpu_ms.size());
        double depth_ms = 0, icp_ms = 0, other_ms = 0;
        for (const auto& name : run.pass_order) {
            double ms = median(run.pass_ms.at(name));
            std::printf("  %-40s %8.3f\n", name.c_str(), ms);
            out["passes"].push_back({{"name", std::string(mname) + "/" + name}, {"median_ms", ms}});
            if (name.rfind("depth.", 0) == 0) depth_ms += ms;
            else if (name.rfind("icp.", 0) == 0) icp_ms += ms;
            else other_ms += ms;
        }
        std::printf("  %-40s %8.3f\n  %-40s %8.3f\n  %-40s %8.3f\n", "stage depth.*", depth_ms, "stage icp.*",
                    icp_ms, "uploads and readback", other_ms);
        std::printf("  %-40s %8.3f\n  %-40s %8.3f\n", "GPU total per frame", median(run.gpu_ms),
                    "wall time per frame (CPU + GPU)", median(run.wall_ms));
    }

    const depth::DepthParams depth_params;
    auto [cv_bilateral, cv_pyramid] = opencv_depth_ms(frames, depth_params);
    auto ours = our_depth_ms(*gpu, *sequence, frames, depth_params);
    if (!ours) {
        std::fprintf(stderr, "headon bench: %s\n", ours.error().reason.c_str());
        return 1;
    }
    char label[96];
    std::snprintf(label, sizeof(label), "opencv.bilateralFilter %dx%d vs depth.filter", 2 * depth_params.bilateral_radius + 1,
                  2 * depth_params.bilateral_radius + 1);
    peers.push_back({label, ours->first, cv_bilateral});
    peers.push_back({"opencv.pyrDown x2 vs depth.downsample x2", ours->second, cv_pyramid});

    if (!skip_open3d) {
        nlohmann::json o3d = run_open3d(sequence_dir, frame_count);
        if (!o3d.is_null()) {
            out["open3d"] = o3d;
            for (auto [method, key] : {std::pair{icp::Method::point_to_plane, "PointToPlane"},
                                       std::pair{icp::Method::hybrid, "Hybrid"}}) {
                double peer_ms = o3d["method"][key]["median_ms"].get<double>();
                peers.push_back({std::string("open3d.odometry.") + key + " vs depth+icp wall time per pair",
                                 median(runs[method].wall_ms), peer_ms});
                peers.push_back({std::string("open3d.odometry.") + key + " vs depth+icp GPU time per pair",
                                 median(runs[method].gpu_ms), peer_ms});
            }
        }
    } else {
        std::fprintf(stderr, "headon bench: Open3D peer skipped (--no-open3d)\n");
    }

    std::printf("\npeers on the same frames (ms, ratio = ours / peer; < 1 means HeadOn is faster)\n");
    for (const Peer& p : peers) {
        double ratio = p.peer_ms > 0 ? p.ours_ms / p.peer_ms : 0;
        std::printf("  %-62s ours %8.2f  peer %8.2f  ratio %5.2f\n", p.name.c_str(), p.ours_ms, p.peer_ms, ratio);
        out["peers"].push_back({{"name", p.name}, {"ours_ms", p.ours_ms}, {"peer_ms", p.peer_ms}, {"ratio", ratio}});
    }
    if (json_path) {
        if (auto ok = io::write_file_atomic(*json_path, out.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon bench: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    return 0;
}

}  // namespace headon::cli
