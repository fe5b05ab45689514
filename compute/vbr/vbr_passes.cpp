#include "compute/vbr/vbr_passes.h"

namespace headon::vbr {

namespace {

glm::uvec3 groups(ImageSize size) {
    constexpr uint32_t g = HEADON_VBR_GROUP;
    return {(size.width + g - 1) / g, (size.height + g - 1) / g, 1};
}

graph::BufferHandle new_buffer(graph::PassBuilder& b, size_t bytes, const char* name) {
    return b.write(b.create_buffer({.size = VkDeviceSize(bytes), .name = name}));
}

}  // namespace

graph::BufferHandle add_cross_projection(graph::FrameGraph& graph, const ProxyCoverage& coverage, const ProxyData& proxy,
                                         const shader::VbrKeyframePoses& poses, ImageSize size) {
    using gpu::BindingKind;
    const gpu::ComputePipeline* pipeline = graph.compute_pipeline(
        {.shader = "vbr/cross_project",
         .bindings = {BindingKind::storage_image, BindingKind::storage_image, BindingKind::storage_buffer,
                      BindingKind::storage_buffer, BindingKind::storage_buffer, BindingKind::storage_buffer,
                      BindingKind::storage_buffer, BindingKind::storage_buffer},
         .push_constant_bytes = sizeof(shader::VbrImagePush)});
    const graph::BufferHandle pose_buffer = graph.upload_new_buffer("vbr.keyframe_poses", &poses, sizeof(poses));
    const shader::VbrImagePush push{size.width, size.height, 0, 0};
    struct Data {
        graph::ImageHandle ids, barycentrics;
        graph::BufferHandle triangles, rest, weights, masks, poses, field;
    };
    return graph.add_pass<Data>(
        "vbr.cross_project", graph::PassKind::compute,
        [&](graph::PassBuilder& b, Data& d) {
            d.ids = b.read(coverage.triangle_id, graph::Access::storage_read);
            d.barycentrics = b.read(coverage.barycentric, graph::Access::storage_read);
            d.triangles = b.read(proxy.triangles);
            d.rest = b.read(proxy.rest);
            d.weights = b.read(proxy.weights);
            d.masks = b.read(proxy.masks);
            d.poses = b.read(pose_buffer);
            d.field = new_buffer(b, part_count * size.pixels() * sizeof(glm::vec4), "vbr.field");
        },
        [pipeline, push, size](const Data& d, graph::PassContext& ctx) {
            ctx.dispatch(pipeline, {d.ids, d.barycentrics, d.triangles, d.rest, d.weights, d.masks, d.poses, d.field}, push,
                         groups(size));
        }).field;
}

graph::BufferHandle add_composite(graph::FrameGraph& graph, graph::BufferHandle field,
                                  const std::array<graph::BufferHandle, part_count>& keyframes,
                                  graph::BufferHandle background, ImageSize size) {
    const gpu::ComputePipeline* pipeline = graph.compute_pipeline(
        {.shader = "vbr/composite",
         .bindings = std::vector<gpu::BindingKind>(6, gpu::BindingKind::storage_buffer),
         .push_constant_bytes = sizeof(shader::VbrImagePush)});
    const shader::VbrImagePush push{size.width, size.height, 0, 0};
    struct Data {
        graph::BufferHandle field, k0, k1, k2, background, out;
    };
    return graph.add_pass<Data>(
        "vbr.composite", graph::PassKind::compute,
        [&](graph::PassBuilder& b, Data& d) {
            d.field = b.read(field);
            d.k0 = b.read(keyframes[0]);
            // One keyframe may serve several parts: the graph takes each read once.
            d.k1 = keyframes[1] == keyframes[0] ? d.k0 : b.read(keyframes[1]);
            d.k2 = keyframes[2] == keyframes[0] ? d.k0 : keyframes[2] == keyframes[1] ? d.k1 : b.read(keyframes[2]);
            d.background = b.read(background);
            d.out = new_buffer(b, size.pixels() * sizeof(uint32_t), "vbr.frame");
        },
        [pipeline, push, size](const Data& d, graph::PassContext& ctx) {
            ctx.dispatch(pipeline, {d.field, d.k0, d.k1, d.k2, d.background, d.out}, push, groups(size));
        }).out;
}

graph::BufferHandle add_baseline(graph::FrameGraph& graph, const ProxyCoverage& coverage, const ProxyData& proxy,
                                 graph::BufferHandle background, ImageSize size) {
    using gpu::BindingKind;
    const gpu::ComputePipeline* pipeline = graph.compute_pipeline(
        {.shader = "vbr/baseline",
         .bindings = {BindingKind::storage_image, BindingKind::storage_image, BindingKind::storage_buffer,
                      BindingKind::storage_buffer, BindingKind::storage_buffer, BindingKind::storage_buffer},
         .push_constant_bytes = sizeof(shader::VbrImagePush)});
    const shader::VbrImagePush push{size.width, size.height, 0, 0};
    struct Data {
        graph::ImageHandle ids, barycentrics;
        graph::BufferHandle triangles, colours, background, out;
    };
    return graph.add_pass<Data>(
        "vbr.baseline", graph::PassKind::compute,
        [&](graph::PassBuilder& b, Data& d) {
            d.ids = b.read(coverage.triangle_id, graph::Access::storage_read);
            d.barycentrics = b.read(coverage.barycentric, graph::Access::storage_read);
            d.triangles = b.read(proxy.triangles);
            d.colours = b.read(proxy.colours);
            d.background = b.read(background);
            d.out = new_buffer(b, size.pixels() * sizeof(uint32_t), "vbr.baseline.frame");
        },
        [pipeline, push, size](const Data& d, graph::PassContext& ctx) {
            ctx.dispatch(pipeline, {d.ids, d.barycentrics, d.triangles, d.colours, d.background, d.out}, push, groups(size));
        }).out;
}

}  // namespace headon::vbr
