#include "compute/segmentation/proxy_masks.h"

#include <algorithm>
#include <string>

#include "compute/common/gpu_run.h"
#include "compute/raster/raster_passes.h"
#include "compute/raster/static_mesh.h"

namespace headon::segmentation {

namespace {
// Frames per graph: each draw has its own set of raster targets (~40 bytes a pixel, 12 MiB at
// 640×480), so a batch stays well inside one memory block's worth of transients per target.
constexpr size_t k_frames_per_graph = 8;
}  // namespace

Result<std::vector<cv::Mat>> render_proxy_masks(gpu::Context& context, graph::TransientPool& pool,
                                                const io::TriangleMesh& proxy, const Intrinsics& camera,
                                                const std::vector<glm::dmat4>& camera_from_proxy,
                                                const std::function<void(size_t, size_t)>& progress) {
    // Uploaded once, with the first batch; the later batches only draw it.
    auto mesh = raster::StaticMesh::create(context, proxy, "segmentation.proxy");
    if (!mesh) return mesh.error();

    std::vector<cv::Mat> masks;
    const size_t n = camera_from_proxy.size();
    for (size_t begin = 0; begin < n; begin += k_frames_per_graph) {
        const size_t end = std::min(n, begin + k_frames_per_graph);
        std::vector<std::vector<float>> depth(end - begin);
        auto ok = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
            for (size_t i = begin; i < end; ++i) {
                const raster::RasterTargets targets =
                    raster::add_mesh_raster(graph, {camera, 0.05f}, mesh->import(graph, glm::mat4(camera_from_proxy[i])));
                const std::string name = "segmentation.proxy.depth." + std::to_string(i);
                gpu_run::read_into(graph, name + ".readback", graph.copy_image_to_new_buffer(name, targets.depth),
                                   depth[i - begin]);
            }
        });
        if (!ok) return ok.error();
        for (const std::vector<float>& d : depth) {
            if (d.size() != size_t(camera.width) * size_t(camera.height))
                return make_error("the proxy raster returned " + std::to_string(d.size()) + " depth samples, expected " +
                                  std::to_string(size_t(camera.width) * size_t(camera.height)));
            const cv::Mat depth_image(camera.height, camera.width, CV_32F, const_cast<float*>(d.data()));
            masks.push_back(depth_image > 0.0f);
        }
        if (progress) progress(end, n);
    }
    return masks;
}

}  // namespace headon::segmentation
