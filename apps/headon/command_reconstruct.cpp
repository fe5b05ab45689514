// `headon reconstruct --sequence DIR --out MESH [--voxel 0.004] [--json FILE] [--max-depth M]
//                     [--first N] [--last M] [--max-blocks N] [--background DIR] [--groundtruth]`
// Fuses an RGB-D sequence into a TSDF with frame-to-model tracking (compute/tsdf/model_tracker.h),
// extracts the surface by marching cubes on the GPU and writes: MESH (.ply or .glb, metres, in the
// first frame's camera), MESH's stem + ".poses.txt" (per-frame camera-to-first-camera poses, TUM
// format) and MESH's stem + ".png" (the mesh rendered from the first camera by the raster pass).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/progress.h"
#include "compute/common/gpu_run.h"
#include "compute/depth/depth_background.h"
#include "compute/eval/reconstruction_eval.h"
#include "compute/mesh/mesh_cleanup.h"
#include "compute/raster/raster_conformance.h"
#include "compute/raster/raster_passes.h"
#include "compute/tsdf/fuse_sequence.h"
#include "engine/io/atomic_file.h"
#include "engine/io/image_write.h"
#include "engine/io/mesh_file.h"
#include "engine/io/rgbd_source.h"
#include "engine/io/tum_trajectory.h"
#include "engine/util/pixel_packing.h"

namespace headon::cli {

namespace {

// Option ranges (the help text states them). The voxel range is the one the TSDF volume accepts
// (compute/tsdf/tsdf_volume.cpp); the depth cut must lie beyond the 0.1 m near cut.
const NumberRange k_voxel_range = NumberRange::closed(0.0005, 0.1, "m");
const NumberRange k_max_depth_range = NumberRange::above(0.1, 20.0, "m");
constexpr int k_max_frame_id = 10'000'000, k_min_blocks = 16, k_max_triangles = 1'000'000'000;

void print_reconstruct_help() {
    std::puts(
        "usage: headon reconstruct --sequence DIR --out MESH [options]\n"
        "  --sequence DIR        a sequence folder (docs/formats.md) or the 7-Scenes layout\n"
        "  --out MESH            the mesh: .ply (binary, with normals if any) or .glb; next to it\n"
        "                        <stem>.poses.txt (TUM, camera to first camera) and <stem>.png (a picture)\n"
        "  --voxel M             TSDF voxel size in metres, 0.0005 .. 0.1 (default 0.004)\n"
        "  --max-depth M         depth cut in metres, above the 0.1 m near cut and at most 20: farther\n"
        "                        samples are ignored (foreground; default 4)\n"
        "  --first N --last M    frame ids to use, 0 .. 10000000 (default: all)\n"
        "  --max-blocks N        TSDF capacity in 8³-voxel blocks, 16 .. 32768 (default 32768)\n"
        "  --background DIR      foreground by background subtraction: a sequence of the empty scene\n"
        "                        (its first frame); samples within --background-margin of it are dropped\n"
        "  --background-margin M metres in front of the background still counted as background,\n"
        "                        0 .. 1 (default 0.1)\n"
        "  --min-component N     drop connected components of fewer triangles (default 500; 0 keeps all)\n"
        "  --fill-holes N        close boundary loops of at most N edges (default 0: none)\n"
        "                        (both 0 .. 1000000000)\n"
        "  --groundtruth         evaluate against the sequence's synthetic ground truth (docs/reconstruction.md):\n"
        "                        surface error (mm) and per-frame pose error, printed and in --json\n"
        "  --json FILE           write frames, ms_per_frame, blocks, bytes, vertices, triangles\n"
        "  --device D --validation");
}

Result<void> write_picture(gpu::Context& context, graph::TransientPool& pool, const io::TriangleMesh& mesh,
                           const Intrinsics& k, const std::filesystem::path& path) {
    std::vector<glm::vec4> positions;
    for (const auto& p : mesh.positions) positions.emplace_back(p, 1.0f);
    std::vector<glm::uvec4> triangles;
    for (const auto& t : mesh.triangles) triangles.emplace_back(t, 0u);
    raster::RasterReadback images;
    auto ok = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
        raster::MeshRasterInput input{gpu_run::upload(graph, "reconstruct.positions", positions),
                                      gpu_run::upload(graph, "reconstruct.triangles", triangles),
                                      uint32_t(triangles.size()), glm::mat4(1.0f), 0, {}};
        raster::RasterTargets targets = raster::add_mesh_raster(graph, {k, 0.05f}, input);
        gpu_run::read_into(graph, "reconstruct.picture", graph.copy_image_to_new_buffer("reconstruct.picture.copy", targets.colour),
                           images.colour);
    });
    if (!ok) return ok;
    Image<glm::u8vec3> picture(k.width, k.height);
    for (size_t i = 0; i < picture.pixels.size() && i < images.colour.size(); ++i) {
        const uint32_t c = images.colour[i];
        picture.pixels[i] = unpack_rgb(c);
    }
    return io::write_png_rgb(path, picture);
}

}  // namespace

int run_reconstruct(Args& args) {
    if (args.flag("--help")) {
        print_reconstruct_help();
        return 0;
    }
    auto sequence_dir = args.value("--sequence");
    auto out_path = args.value("--out");
    auto json_path = args.value("--json");
    const double voxel = args.number("--voxel", 0.004, k_voxel_range);
    const double max_depth = args.number("--max-depth", 4.0, k_max_depth_range);
    const int first = args.integer("--first", -1, 0, k_max_frame_id);
    const int last = args.integer("--last", -1, 0, k_max_frame_id);
    const int max_blocks = args.integer("--max-blocks", 32768, k_min_blocks, int(tsdf::k_max_blocks));
    auto background_dir = args.value("--background");
    const double background_margin = args.number("--background-margin", 0.1, NumberRange::closed(0.0, 1.0, "m"));
    const bool groundtruth = args.flag("--groundtruth");
    mesh::MeshCleanupParams cleanup;
    cleanup.min_component_triangles = uint32_t(args.integer("--min-component", 500, 0, k_max_triangles));
    cleanup.max_hole_edges = uint32_t(args.integer("--fill-holes", 0, 0, k_max_triangles));
    auto gpu = open_gpu(args, "reconstruct");
    if (!args.finish("reconstruct")) return 2;
    if (!sequence_dir || !out_path) {
        std::fprintf(stderr, "headon reconstruct: --sequence DIR and --out MESH are required\n");
        print_reconstruct_help();
        return 2;
    }
    const std::filesystem::path mesh_path = *out_path;
    const std::string ext = mesh_path.extension().string();
    if (ext != ".ply" && ext != ".glb") {
        std::fprintf(stderr, "headon reconstruct: --out must end in .ply or .glb, got '%s'\n", out_path->c_str());
        return 2;
    }
    if (const auto parent = mesh_path.parent_path(); !parent.empty() && !std::filesystem::is_directory(parent)) {
        std::fprintf(stderr, "headon reconstruct: --out: the folder '%s' does not exist\n", parent.c_str());
        return 2;
    }
    if (!gpu) return 1;
    auto source = io::open_rgbd_source(*sequence_dir);
    if (!source) {
        std::fprintf(stderr, "headon reconstruct: %s\n", source.error().reason.c_str());
        return 1;
    }
    std::vector<int> ids;
    for (int id : (*source)->frame_ids())
        if ((first < 0 || id >= first) && (last < 0 || id <= last)) ids.push_back(id);
    if (ids.empty()) {
        std::fprintf(stderr, "headon reconstruct: no frames in %s\n", sequence_dir->c_str());
        return 1;
    }

    // The empty scene's depth: samples at or behind it (less the margin) are background.
    Image<uint16_t> background;
    if (background_dir) {
        auto loaded = depth::load_depth_background(*background_dir, (*source)->intrinsics());
        if (!loaded) {
            std::fprintf(stderr, "headon reconstruct: --background: %s\n", loaded.error().reason.c_str());
            return 1;
        }
        background = std::move(*loaded);
    }

    tsdf::FusionParams params;
    params.tracker.depth.depth_max_m = float(max_depth);
    params.tracker.tsdf.voxel_size_m = float(voxel);
    params.tracker.tsdf.max_blocks = uint32_t(std::max(max_blocks, 0));
    params.cleanup = cleanup;
    params.background_margin_m = background_margin;
    graph::TransientPool pool(*gpu);
    Progress progress("headon reconstruct: frame", ids.size());
    auto fused = tsdf::fuse_sequence(*gpu, pool, **source, ids, background, params,
                                     [&](size_t done, size_t, int id, double ms, float inliers, uint32_t blocks) {
                                         progress.update(done, "(%d), %.1f ms, %.0f inliers, %u blocks", id, ms, inliers, blocks);
                                     });
    progress.end_line();
    if (!fused) {
        std::fprintf(stderr, "headon reconstruct: %s\n", fused.error().reason.c_str());
        return 1;
    }
    io::TriangleMesh& mesh = fused->mesh;
    std::vector<io::TumPose> poses;
    for (size_t i = 0; i < fused->ids.size(); ++i) poses.push_back(io::to_tum_pose(fused->timestamps_s[i], fused->camera_to_first[i]));
    const std::vector<glm::dmat4>& camera_to_first = fused->camera_to_first;
    const auto* cleaned = &fused->cleanup;
    const size_t raw_triangles = fused->raw_triangles;
    const double extract_ms = fused->extract_ms;
    auto written = ext == ".ply" ? io::write_ply(mesh_path, mesh) : io::write_glb(mesh_path, mesh);
    if (!written) {
        std::fprintf(stderr, "headon reconstruct: %s\n", written.error().reason.c_str());
        return 1;
    }
    std::filesystem::path stem = mesh_path;
    stem.replace_extension();
    if (auto ok = io::write_tum_trajectory(stem.string() + ".poses.txt", poses); !ok) {
        std::fprintf(stderr, "headon reconstruct: %s\n", ok.error().reason.c_str());
        return 1;
    }
    if (auto ok = write_picture(*gpu, pool, mesh, (*source)->intrinsics(), stem.string() + ".png"); !ok) {
        std::fprintf(stderr, "headon reconstruct: picture: %s\n", ok.error().reason.c_str());
        return 1;
    }
    if (gpu->validation_message_count()) {
        std::fprintf(stderr, "headon reconstruct: %u validation message(s)\n", gpu->validation_message_count());
        return 1;
    }
    const uint32_t blocks = fused->blocks;
    const uint64_t bytes = fused->bytes;
    const double ms_per_frame = fused->ms_per_frame;
    nlohmann::json evaluation;
    if (groundtruth) {
        std::fprintf(stderr, "headon reconstruct: evaluating against the ground truth\n");
        auto evaluated = eval::evaluate_reconstruction(*gpu, pool, {.sequence_dir = *sequence_dir, .source = source->get(),
                                                         .ids = ids, .camera_to_first = camera_to_first,
                                                         .mesh = &mesh, .max_depth_m = max_depth});
        if (!evaluated) {
            std::fprintf(stderr, "headon reconstruct: %s\n", evaluated.error().reason.c_str());
            return 1;
        }
        evaluation = std::move(*evaluated);
    }
    std::printf("sequence      %s (%zu frames)\n", sequence_dir->c_str(), ids.size());
    std::printf("mesh          %s: %zu vertices, %zu triangles (extraction %.1f ms)\n", mesh_path.c_str(),
                mesh.positions.size(), mesh.triangles.size(), extract_ms);
    std::printf("cleanup       %zu → %zu triangles: %u of %u components dropped (%u triangles, %u non-manifold), %u holes filled\n",
                raw_triangles, mesh.triangles.size(), cleaned->components_dropped, cleaned->components,
                cleaned->triangles_dropped, cleaned->non_manifold, cleaned->holes_filled);
    std::printf("volume        %u blocks of %u, %.1f MiB in use (%.1f MiB held), voxel %.4f m\n", blocks,
                params.tracker.tsdf.max_blocks, bytes / 1048576.0, fused->capacity_bytes / 1048576.0, voxel);
    std::printf("ms per frame  %.1f (mean wall time: upload, preprocessing, ray cast, ICP, fusion)\n", ms_per_frame);
    if (!evaluation.is_null()) {
        std::printf("surface       reconstruction → truth: mean %.2f mm, p95 %.2f mm, max %.1f mm (%zu vertices)\n",
                    evaluation["surface_mean_mm"].get<double>(), evaluation["surface_p95_mm"].get<double>(),
                    evaluation["surface_max_mm"].get<double>(), evaluation["surface_vertices"].get<size_t>());
        std::printf("completeness  truth seen → reconstruction: mean %.2f mm, p95 %.2f mm (%zu of %zu vertices)\n",
                    evaluation["completeness_mean_mm"].get<double>(), evaluation["completeness_p95_mm"].get<double>(),
                    evaluation["groundtruth_vertices_seen"].get<size_t>(), evaluation["groundtruth_vertices"].get<size_t>());
        std::printf("pose error    median %.3f deg, %.2f mm at the camera, %.2f mm at the torso joint (max %.3f deg, %.2f mm)\n",
                    evaluation["pose_rot_median_deg"].get<double>(), evaluation["pose_trans_median_mm"].get<double>(),
                    evaluation["pose_actor_median_mm"].get<double>(), evaluation["pose_rot_max_deg"].get<double>(),
                    evaluation["pose_trans_max_mm"].get<double>());
    }
    if (json_path) {
        nlohmann::json out = {{"sequence", *sequence_dir}, {"frames", int(ids.size())},
                              {"ms_per_frame", ms_per_frame},  {"extract_ms", extract_ms},
                              {"blocks", blocks},              {"bytes", bytes},
                              {"vertices", mesh.positions.size()}, {"triangles", mesh.triangles.size()},
                              {"voxel_m", voxel},
                              {"raw_triangles", raw_triangles},
                              {"components_dropped", cleaned->components_dropped},
                              {"holes_filled", cleaned->holes_filled}};
        if (!evaluation.is_null()) out.update(evaluation);
        if (auto ok = io::write_file_atomic(*json_path, out.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon reconstruct: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    return 0;
}

}  // namespace headon::cli
