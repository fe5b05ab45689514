#pragma once
// The initial mask of each frame: the proxy mesh re-projected into it by the raster pass
// (compute/raster, raster.mesh) at the frame's pose; a pixel is covered where the depth target is
// nonzero (something was drawn).
#include <functional>
#include <vector>

#include <glm/ext/matrix_double4x4.hpp>
#include <opencv2/core.hpp>

#include "engine/graph/frame_graph.h"
#include "engine/io/mesh_file.h"
#include "engine/util/camera.h"
#include "engine/util/result.h"

namespace headon::segmentation {

// One CV_8U mask (255 covered, 0 not) per pose, of the intrinsics' size; `camera_from_proxy[i]`
// maps the proxy's coordinates into camera i. Several frames share one graph (the mesh uploaded
// once per graph). `progress(done, total)` after each graph.
Result<std::vector<cv::Mat>> render_proxy_masks(gpu::Context& context, graph::TransientPool& pool,
                                                const io::TriangleMesh& proxy, const Intrinsics& camera,
                                                const std::vector<glm::dmat4>& camera_from_proxy,
                                                const std::function<void(size_t, size_t)>& progress = {});

}  // namespace headon::segmentation
