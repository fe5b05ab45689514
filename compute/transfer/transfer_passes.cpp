#include "compute/transfer/transfer_passes.h"

#include <cmath>

#include "common/face_interface.h"
#include "compute/common/gpu_run.h"
#include "compute/common/pass_helpers.h"

namespace headon::transfer {

namespace {

using graph::BufferHandle;
using graph::PassBuilder;
using graph::PassContext;
using graph::PassKind;
using passes::storage_buffers_pipeline;

uint32_t groups_for(uint32_t items) { return (items + HEADON_TRANSFER_WORKGROUP - 1) / HEADON_TRANSFER_WORKGROUP; }

// The delta kernel's groups of 8 targets that hold expressions first … first + count − 1.
uint32_t target_groups(uint32_t first, uint32_t count) {
    if (count == 0) return 0;
    return (first + count - 1) / HEADON_FACE_TARGETS_PER_GROUP - first / HEADON_FACE_TARGETS_PER_GROUP + 1;
}

}  // namespace

TransferSurfaceBuffers upload_transfer_surface(graph::FrameGraph& graph, const TransferSurface& s) {
    TransferSurfaceBuffers b;
    b.grid = graph.upload_new_buffer("transfer.grid", &s.grid.info, sizeof(s.grid.info));
    b.cell_start = gpu_run::upload(graph, "transfer.cell_start", s.grid.cell_start);
    b.cell_points = gpu_run::upload(graph, "transfer.cell_points", s.grid.cell_vertices);
    b.points = gpu_run::upload(graph, "transfer.points", s.points);
    b.fan_ranges = gpu_run::upload(graph, "transfer.fan_ranges", s.fan_ranges);
    b.fan_triangles = gpu_run::upload(graph, "transfer.fan_triangles", s.fan_triangles);
    b.positions = gpu_run::upload(graph, "transfer.positions", s.positions);
    b.triangles = gpu_run::upload(graph, "transfer.triangles", s.triangles);
    b.vertex_masks = gpu_run::upload(graph, "transfer.vertex_masks", s.vertex_masks);
    return b;
}

ProxyBuffers upload_proxy(graph::FrameGraph& graph, const std::vector<glm::vec4>& points,
                          const std::vector<glm::vec4>& normals) {
    return {gpu_run::upload(graph, "transfer.proxy_points", points),
            gpu_run::upload(graph, "transfer.proxy_normals", normals), uint32_t(points.size())};
}

shader::TransferCorrespondencePush correspondence_push(uint32_t proxy_count, const TransferParams& params) {
    shader::TransferCorrespondencePush push{};
    push.proxy_count = proxy_count;
    push.max_distance_m = params.max_distance_m;
    push.min_normal_cos = std::cos(params.max_normal_angle_deg * float(M_PI) / 180.0f);
    return push;
}

shader::TransferDeltaPush delta_push(const face::FaceModel& model, uint32_t proxy_count, const glm::dmat4& model_to_proxy) {
    shader::TransferDeltaPush push{};
    push.rotation = glm::mat4(glm::dmat4(glm::dmat3(model_to_proxy)));
    push.proxy_count = proxy_count;
    push.vertex_count = model.vertex_count();
    push.first_target = model.identity_count;
    push.target_count = model.expression_count;
    return push;
}

CorrespondenceBuffers add_correspondences(graph::FrameGraph& graph, const TransferSurfaceBuffers& surface,
                                          const ProxyBuffers& proxy, const shader::TransferCorrespondencePush& push) {
    const gpu::ComputePipeline* pipeline =
        graph.compute_pipeline(storage_buffers_pipeline("transfer/correspondences", 13, sizeof(push)));
    struct Data {
        BufferHandle in[11], correspondences, masks;
    };
    const Data& d = graph.add_pass<Data>(
        "transfer.correspondences", PassKind::compute,
        [&](PassBuilder& b, Data& d) {
            const BufferHandle inputs[11] = {surface.grid,       surface.cell_start,    surface.cell_points,
                                             surface.points,     surface.fan_ranges,    surface.fan_triangles,
                                             surface.positions,  surface.triangles,     surface.vertex_masks,
                                             proxy.points,       proxy.normals};
            for (int k = 0; k < 11; ++k) d.in[k] = b.read(inputs[k]);
            d.correspondences = b.write(b.create_buffer(
                {.size = VkDeviceSize(proxy.count) * sizeof(shader::TransferCorrespondence), .name = "transfer.correspondences"}));
            d.masks = b.write(b.create_buffer({.size = VkDeviceSize(proxy.count) * 16, .name = "transfer.masks"}));
        },
        [pipeline, push](const Data& d, PassContext& ctx) {
            ctx.dispatch(pipeline,
                         {d.in[0], d.in[1], d.in[2], d.in[3], d.in[4], d.in[5], d.in[6], d.in[7], d.in[8], d.in[9],
                          d.in[10], d.correspondences, d.masks},
                         push, {groups_for(push.proxy_count), 1, 1});
        });
    return {d.correspondences, d.masks};
}

BufferHandle add_transferred_deltas(graph::FrameGraph& graph, const face::FaceModelBuffers& model,
                                    const TransferSurfaceBuffers& surface, BufferHandle correspondences,
                                    const shader::TransferDeltaPush& push) {
    const gpu::ComputePipeline* pipeline =
        graph.compute_pipeline(storage_buffers_pipeline("transfer/deltas", 5, sizeof(push)));
    struct Data {
        BufferHandle correspondences, triangles, deltas, scales, out;
    };
    return graph
        .add_pass<Data>(
            "transfer.deltas", PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.correspondences = b.read(correspondences);
                d.triangles = b.read(surface.triangles);
                d.deltas = b.read(model.deltas);
                d.scales = b.read(model.scales);
                d.out = b.write(b.create_buffer(
                    {.size = VkDeviceSize(push.proxy_count) * push.target_count * 16, .name = "transfer.deltas"}));
            },
            [pipeline, push](const Data& d, PassContext& ctx) {
                ctx.dispatch(pipeline, {d.correspondences, d.triangles, d.deltas, d.scales, d.out}, push,
                             {groups_for(push.proxy_count), target_groups(push.first_target, push.target_count), 1});
            })
        .out;
}

}  // namespace headon::transfer
