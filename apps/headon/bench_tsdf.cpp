// `headon bench --tsdf [--sequence DIR] [--frames N] [--voxel M] [--max-depth M] [--json FILE]
// [--no-open3d]`: TSDF integration and mesh extraction against Open3D's ScalableTSDFVolume on the
// same frames, poses and voxel size, as ratios. The poses come from a first, untimed run of our
// frame-to-model tracker; then a fresh volume integrates every frame at those poses (timed: wall
// time per frame with upload and depth conversion, and the GPU time of the tsdf.* passes), marching
// cubes extracts the mesh (wall time with readback), and apps/bench/open3d_tsdf_peer.py does the
// same with Debian's Open3D (python3-open3d 0.16 under /usr/bin/python3: PyPI's 0.20 legacy
// ScalableTSDFVolume returns an empty mesh here, docs/performance.md, "Peers") on the same depth images, after
// checking that its mesh is non-empty and lies where ours does. A benchmark, not a test.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/progress.h"
#include "compute/depth/depth_passes.h"
#include "compute/depth/depth_upload.h"
#include "compute/icp/icp_passes.h"
#include "compute/mesh/marching_cubes.h"
#include "compute/tsdf/model_tracker.h"
#include "engine/io/atomic_file.h"
#include "engine/io/image_write.h"
#include "engine/io/rgbd_source.h"
#include "engine/io/sequence_json.h"
#include "engine/util/statistics.h"

namespace headon::cli {

int run_bench_tsdf(Args& args) {
    const std::string sequence_dir = args.value("--sequence").value_or(std::string(HEADON_SHARED_DIR) + "/data/rgbd/7scenes_redkitchen");
    // The ranges of `headon reconstruct` (the TSDF's voxel sizes; a cut beyond the 0.1 m near cut).
    const int frame_count = args.integer("--frames", 100, 1, 100'000);
    const double voxel = args.number("--voxel", 0.004, NumberRange::closed(0.0005, 0.1, "m"));
    const double max_depth = args.number("--max-depth", 1.5, NumberRange::above(0.1, 20.0, "m"));
    auto json_path = args.value("--json");
    const bool skip_open3d = args.flag("--no-open3d");
    auto gpu = open_gpu(args, "bench");
    if (!args.finish("bench")) return 2;
    if (!gpu) return 1;
    auto source = io::open_rgbd_source(sequence_dir);
    if (!source) {
        std::fprintf(stderr, "headon bench: %s\n", source.error().reason.c_str());
        return 1;
    }
    std::vector<int> ids((*source)->frame_ids().begin(),
                         (*source)->frame_ids().begin() + std::min<size_t>(size_t(frame_count), (*source)->frame_ids().size()));
    const Intrinsics k = (*source)->intrinsics();
    std::vector<Image<uint16_t>> frames;
    for (int id : ids) {
        auto frame = (*source)->load(id, false);
        if (!frame) {
            std::fprintf(stderr, "headon bench: %s\n", frame.error().reason.c_str());
            return 1;
        }
        frames.push_back(std::move(frame->depth_mm));
    }

    // Poses by frame-to-model tracking (untimed).
    tsdf::ModelTrackerParams params;
    params.depth.depth_max_m = float(max_depth);
    params.tsdf.voxel_size_m = float(voxel);
    std::vector<glm::dmat4> poses;
    {
        auto tracker = tsdf::ModelTracker::create(*gpu, k, params, false);
        if (!tracker) {
            std::fprintf(stderr, "headon bench: %s\n", tracker.error().reason.c_str());
            return 1;
        }
        Progress tracking("headon bench: tracking", frames.size());
        for (size_t i = 0; i < frames.size(); ++i) {
            auto step = (*tracker)->track(frames[i], nullptr);
            if (!step) {
                tracking.end_line();
                std::fprintf(stderr, "headon bench: tracking frame %d: %s\n", ids[i], step.error().reason.c_str());
                return 1;
            }
            poses.push_back(step->camera_to_world);
            tracking.update(i + 1);
        }
    }

    // Timed: integration at the known poses, then extraction.
    auto volume = tsdf::TsdfVolume::create(*gpu, params.fusion_params(), "bench.tsdf");
    if (!volume) {
        std::fprintf(stderr, "headon bench: %s\n", volume.error().reason.c_str());
        return 1;
    }
    graph::TransientPool pool(*gpu);
    depth::DepthParams depth_params = params.depth;
    depth_params.levels = 1;
    std::vector<double> wall_ms, gpu_ms;
    shader::TsdfCounters counters{};
    for (size_t i = 0; i < frames.size(); ++i) {
        const auto start = std::chrono::steady_clock::now();
        graph::FrameGraph graph(gpu.get(), &pool);
        auto input = depth::add_frame_upload(graph, k, frames[i], nullptr, false, "bench", "bench");
        if (!input) {
            std::fprintf(stderr, "headon bench: frame %d: %s\n", ids[i], input.error().reason.c_str());
            return 1;
        }
        depth::DepthPyramid pyramid = depth::add_depth_preprocessing(graph, *input, depth_params);
        tsdf::VolumeHandles handles = volume->import(graph);
        const shader::IcpState identity = icp::make_state(glm::mat4(1.0f));
        graph::BufferHandle pose = graph.upload_new_buffer("bench.pose", &identity, sizeof(identity));
        volume->add_integrate(graph, handles, pyramid.levels[0].depth, {}, pose, glm::mat4(poses[i]), k, uint32_t(i + 1));
        volume->add_counters_readback(graph, handles, counters);
        if (auto ok = graph.compile(); !ok) {
            std::fprintf(stderr, "headon bench: %s\n", ok.error().reason.c_str());
            return 1;
        }
        if (auto ok = graph.execute(); !ok) {
            std::fprintf(stderr, "headon bench: %s\n", ok.error().reason.c_str());
            return 1;
        }
        if (auto ok = volume->check_counters(counters); !ok) {
            std::fprintf(stderr, "headon bench: %s\n", ok.error().reason.c_str());
            return 1;
        }
        wall_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        gpu_ms.push_back(graph.profile().stage_ms("tsdf."));
    }
    const auto extract_start = std::chrono::steady_clock::now();
    auto extracted = mesh::extract_mesh(*gpu, pool, *volume, counters.blocks);
    if (!extracted) {
        std::fprintf(stderr, "headon bench: %s\n", extracted.error().reason.c_str());
        return 1;
    }
    const double extract_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - extract_start).count();
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (const auto& p : extracted->mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double ours_integrate = median(wall_ms), ours_gpu = median(gpu_ms);
    std::printf("tsdf bench: %s, %zu frames, voxel %.4f m, depth ≤ %.2f m, on %s\n", sequence_dir.c_str(), frames.size(),
                voxel, max_depth, gpu->info().name.c_str());
    std::printf("  ours: integrate %.2f ms per frame (median wall, with upload and depth conversion; tsdf.* GPU passes %.2f ms), "
                "extract %.1f ms, %u blocks, %zu vertices, %zu triangles\n",
                ours_integrate, ours_gpu, extract_ms, counters.blocks, extracted->mesh.positions.size(),
                extracted->mesh.triangles.size());
    nlohmann::json out = {{"sequence", sequence_dir},  {"frames", frames.size()},     {"voxel_m", voxel},
                          {"max_depth_m", max_depth},  {"device", gpu->info().name}, {"integrate_wall_ms", ours_integrate},
                          {"integrate_gpu_ms", ours_gpu}, {"extract_ms", extract_ms}, {"blocks", counters.blocks},
                          {"vertices", extracted->mesh.positions.size()}, {"triangles", extracted->mesh.triangles.size()},
                          {"bbox_min", {lo.x, lo.y, lo.z}}, {"bbox_max", {hi.x, hi.y, hi.z}}};

    if (skip_open3d) {
        std::fprintf(stderr, "headon bench: Open3D peer skipped (--no-open3d)\n");
    } else {
        // The same depth images (after loading: millimetres) and poses, for the peer.
        const std::filesystem::path dir =
            std::filesystem::temp_directory_path() / ("headon-bench-tsdf-" + std::to_string(getpid()));
        std::filesystem::create_directories(dir);
        nlohmann::json job = {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy},
                              // Open3D puts pixel centres at integers, the engine at +0.5.
                              {"cx", k.cx - 0.5}, {"cy", k.cy - 0.5}, {"voxel_m", voxel},
                              {"sdf_trunc_m", params.tsdf.truncation()}, {"depth_trunc_m", max_depth},
                              {"frames", nlohmann::json::array()}};
        for (size_t i = 0; i < frames.size(); ++i) {
            const std::filesystem::path file = dir / (std::to_string(i) + ".png");
            if (auto ok = io::write_png_u16(file, frames[i]); !ok) {
                std::fprintf(stderr, "headon bench: %s\n", ok.error().reason.c_str());
                return 1;
            }
            job["frames"].push_back({{"depth", file.string()}, {"camera_to_world", io::rigid_rows_json(poses[i])}});
        }
        std::ofstream(dir / "job.json") << job.dump();
        const std::string script = std::string(HEADON_SOURCE_DIR) + "/apps/bench/open3d_tsdf_peer.py";
        const std::string cmd = "/usr/bin/python3 '" + script + "' --job '" + (dir / "job.json").string() + "' --out '" +
                                (dir / "peer.json").string() + "' >&2";
        std::fprintf(stderr, "headon bench: running Open3D's ScalableTSDFVolume on the same %zu frames\n", frames.size());
        nlohmann::json peer;
        if (std::system(cmd.c_str()) == 0) {
            std::ifstream in(dir / "peer.json");
            peer = nlohmann::json::parse(in, nullptr, false);
        } else {
            std::fprintf(stderr, "headon bench: Open3D peer skipped or failed (see above; it needs Debian's python3-open3d)\n");
        }
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
        // The peer's mesh must be the same surface (near the same extent and size) for a ratio to mean anything.
        bool sane = peer.is_object() && peer.contains("integrate_ms");
        if (sane) {
            double worst = 0;
            for (int a = 0; a < 3; ++a)
                worst = std::max({worst, std::abs(peer["bbox_min"][a].get<double>() - lo[a]),
                                  std::abs(peer["bbox_max"][a].get<double>() - hi[a])});
            const double count_ratio = double(peer["vertices"].get<int>()) / double(std::max<size_t>(extracted->mesh.positions.size(), 1));
            std::printf("  open3d's mesh against ours: bounding boxes within %.1f mm, %.2f× the vertices\n", 1000 * worst, count_ratio);
            if (worst > 0.03 || count_ratio < 0.5 || count_ratio > 2.0) {
                std::fprintf(stderr, "headon bench: Open3D's mesh is not the same surface (bounding boxes %.1f mm apart, %.2f× the "
                             "vertices): no ratio\n", 1000 * worst, count_ratio);
                sane = false;
            }
            out["open3d_bbox_diff_m"] = worst;
        }
        if (sane) {
            const double p_int = peer["integrate_ms"].get<double>(), p_ext = peer["extract_ms"].get<double>();
            std::printf("  open3d %s ScalableTSDFVolume: integrate %.2f ms per frame (median), extract %.1f ms, %d vertices, "
                        "%d triangles\n",
                        peer["version"].get<std::string>().c_str(), p_int, p_ext, peer["vertices"].get<int>(),
                        peer["triangles"].get<int>());
            std::printf("  ratio (ours / open3d; < 1: HeadOn faster): integrate wall %.2f, integrate GPU %.2f, extract %.2f, "
                        "integrate + extract (all frames) %.2f\n",
                        ours_integrate / p_int, ours_gpu / p_int, extract_ms / p_ext,
                        (ours_integrate * double(frames.size()) + extract_ms) / (p_int * double(frames.size()) + p_ext));
            out["open3d"] = peer;
            out["ratio_integrate_wall"] = ours_integrate / p_int;
            out["ratio_integrate_gpu"] = ours_gpu / p_int;
            out["ratio_extract"] = extract_ms / p_ext;
            out["ratio_total"] = (ours_integrate * double(frames.size()) + extract_ms) / (p_int * double(frames.size()) + p_ext);
        }
    }
    if (json_path)
        if (auto ok = io::write_file_atomic(*json_path, out.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon bench: %s\n", ok.error().reason.c_str());
            return 1;
        }
    return 0;
}

}  // namespace headon::cli
