#include "compute/tsdf/fuse_sequence.h"

#include <chrono>

#include "compute/depth/depth_background.h"
#include "compute/mesh/marching_cubes.h"

namespace headon::tsdf {

Result<FusedSequence> fuse_sequence(gpu::Context& context, graph::TransientPool& pool, const io::RgbdSource& source,
                                    const std::vector<int>& ids, const Image<uint16_t>& background,
                                    const FusionParams& params, const FusionProgress& progress) {
    if (ids.empty()) return make_error("no frames to fuse");
    auto created = ModelTracker::create(context, source.intrinsics(), params.tracker, params.with_color);
    if (!created) return created.error();
    auto& tracker = **created;
    FusedSequence fused;
    double total_ms = 0;
    for (size_t i = 0; i < ids.size(); ++i) {
        auto frame = source.load(ids[i], params.with_color);
        if (!frame) return frame.error();
        if (params.with_color && frame->color.pixels.empty())
            return make_error("frame " + std::to_string(ids[i]) + " has no colour registered to its depth");
        if (!background.pixels.empty())
            if (auto removed = depth::remove_depth_background(frame->depth_mm, background, params.background_margin_m); !removed)
                return make_error("frame " + std::to_string(ids[i]) + ": " + removed.error().reason);
        auto step = tracker.track(frame->depth_mm, params.with_color ? &frame->color : nullptr);
        if (!step) return make_error("frame " + std::to_string(ids[i]) + ": " + step.error().reason);
        total_ms += step->wall_ms;
        fused.ids.push_back(ids[i]);
        fused.timestamps_s.push_back(frame->timestamp_s);
        fused.camera_to_first.push_back(step->camera_to_world);
        if (progress) progress(i + 1, ids.size(), ids[i], step->wall_ms, step->inliers, tracker.counters().blocks);
    }
    const auto extract_start = std::chrono::steady_clock::now();
    auto extracted = mesh::extract_mesh(context, pool, tracker.volume(), tracker.counters().blocks);
    if (!extracted) return extracted.error();
    fused.extract_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - extract_start).count();
    fused.mesh = std::move(extracted->mesh);
    fused.raw_triangles = fused.mesh.triangles.size();
    auto cleaned = mesh::cleanup_mesh(fused.mesh, params.cleanup);
    if (!cleaned) return make_error("cleanup: " + cleaned.error().reason);
    fused.cleanup = *cleaned;
    if (fused.mesh.triangles.empty())
        return make_error("the fused volume holds no surface (check the depth cut and the frames)");
    fused.ms_per_frame = total_ms / double(ids.size());
    fused.blocks = tracker.counters().blocks;
    fused.bytes = uint64_t(fused.blocks) * tracker.volume().block_bytes() + tracker.volume().table_bytes();
    fused.capacity_bytes = tracker.volume().capacity_bytes();
    return fused;
}

}  // namespace headon::tsdf
