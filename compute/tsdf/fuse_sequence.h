#pragma once
// A recording fused into the proxy mesh (paper §4.2): frame-to-model tracking and TSDF fusion
// (model_tracker.h) over the chosen frames, optionally with the empty scene's depth removed first,
// then marching cubes on the GPU and the mesh cleanup. `headon reconstruct` and `headon calibrate`
// both call this; they differ only in what they write.
#include <functional>
#include <vector>

#include <glm/ext/matrix_double4x4.hpp>

#include "compute/mesh/mesh_cleanup.h"
#include "compute/tsdf/model_tracker.h"
#include "engine/graph/transient_pool.h"
#include "engine/io/mesh_file.h"
#include "engine/io/rgbd_source.h"

namespace headon::tsdf {

struct FusionParams {
    ModelTrackerParams tracker;
    mesh::MeshCleanupParams cleanup;
    double background_margin_m = 0.1;  // samples within this of the empty scene's depth are dropped
    // Hand the frames' colour to the tracker (set tracker.tsdf.color as well for a colour volume:
    // the mesh then has vertex colours): only for a source whose colour is registered to depth
    // (io::RgbdSource hands colour out only then); an error otherwise.
    bool with_color = false;
};

struct FusedSequence {
    io::TriangleMesh mesh;                 // in the first fused frame's camera, metres
    std::vector<int> ids;                  // the frames fused
    std::vector<double> timestamps_s;      // per fused frame
    std::vector<glm::dmat4> camera_to_first;
    double ms_per_frame = 0, extract_ms = 0;
    size_t raw_triangles = 0;
    mesh::MeshCleanupStats cleanup;
    uint32_t blocks = 0;
    uint64_t bytes = 0, capacity_bytes = 0;
};

// Per frame, after it is fused: (done, total, id, wall ms, inliers, blocks in use).
using FusionProgress = std::function<void(size_t done, size_t total, int id, double ms, float inliers, uint32_t blocks)>;

// `background`: empty, or the empty scene's depth (depth_background.h) of the source's size.
// Errors name the frame (unreadable, tracking failure) or say the volume holds no surface.
Result<FusedSequence> fuse_sequence(gpu::Context& context, graph::TransientPool& pool, const io::RgbdSource& source,
                                    const std::vector<int>& ids, const Image<uint16_t>& background,
                                    const FusionParams& params, const FusionProgress& progress = {});

}  // namespace headon::tsdf
