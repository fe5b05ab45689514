#pragma once
// The blendshape transfer on the GPU as frame-graph passes (issue 9 item 4):
//
//   transfer.correspondences   per proxy vertex: the closest point on the posed model surface
//                              (grid → nearest vertex → its triangles), kept or pruned by distance
//                              and normal, and the model's region masks interpolated there
//   transfer.deltas            per proxy vertex and group of 8 targets: the model's expression
//                              displacements interpolated at that point, rotated into proxy space
//
// CPU reference: transfer_reference.h. Layouts: glsl/common/transfer_interface.h.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "common/transfer_interface.h"
#include "compute/face/blendshape_passes.h"
#include "compute/transfer/transfer_surface.h"
#include "engine/graph/frame_graph.h"

namespace headon::transfer {

struct TransferSurfaceBuffers {
    graph::BufferHandle grid, cell_start, cell_points, points, fan_ranges, fan_triangles, positions, triangles,
        vertex_masks;
};
TransferSurfaceBuffers upload_transfer_surface(graph::FrameGraph& graph, const TransferSurface& surface);

struct ProxyBuffers {
    graph::BufferHandle points, normals;  // vec4 per proxy vertex (normals unit)
    uint32_t count = 0;
};
ProxyBuffers upload_proxy(graph::FrameGraph& graph, const std::vector<glm::vec4>& points,
                          const std::vector<glm::vec4>& normals);

struct CorrespondenceBuffers {
    graph::BufferHandle correspondences;  // TransferCorrespondence per proxy vertex
    graph::BufferHandle masks;            // vec4 per proxy vertex (model_masks.h channels)
};
CorrespondenceBuffers add_correspondences(graph::FrameGraph& graph, const TransferSurfaceBuffers& surface,
                                          const ProxyBuffers& proxy, const shader::TransferCorrespondencePush& push);

// vec4 per (expression, proxy vertex): [j · proxy_count + vertex], xyz metres in proxy space.
graph::BufferHandle add_transferred_deltas(graph::FrameGraph& graph, const face::FaceModelBuffers& model,
                                           const TransferSurfaceBuffers& surface,
                                           graph::BufferHandle correspondences, const shader::TransferDeltaPush& push);

shader::TransferCorrespondencePush correspondence_push(uint32_t proxy_count, const TransferParams& params);
shader::TransferDeltaPush delta_push(const face::FaceModel& model, uint32_t proxy_count, const glm::dmat4& model_to_proxy);

}  // namespace headon::transfer
