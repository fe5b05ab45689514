#include "compute/vbr/field_extension.h"

#include <cassert>

#include "common/vbr_field_interface.h"
#include "compute/common/pass_helpers.h"

namespace headon::vbr {

namespace {

using graph::BufferHandle;
using graph::PassBuilder;
using graph::PassContext;
using graph::PassKind;

constexpr VkDeviceSize kBytesPerValue = 16;  // vec4

// 8×8 pixels per group, the layer in z: every layer of a level in one dispatch.
glm::uvec3 pixel_groups(glm::uvec2 size, uint32_t layers) { return {(size.x + 7) / 8, (size.y + 7) / 8, layers}; }

VkDeviceSize level_bytes(glm::uvec2 size, uint32_t layers) {
    return VkDeviceSize(size.x) * size.y * layers * kBytesPerValue;
}

BufferHandle add_pull(graph::FrameGraph& graph, BufferHandle fine, glm::uvec2 fine_size, glm::uvec2 coarse_size,
                      uint32_t layers, const std::string& name) {
    const shader::FieldLevelPush push{fine_size.x, fine_size.y, coarse_size.x, coarse_size.y, layers, 0, 0, 0};
    const gpu::ComputePipeline* pipeline =
        graph.compute_pipeline(passes::storage_buffers_pipeline("vbr/field_pull", 2, sizeof(push)));
    struct Data {
        BufferHandle fine, coarse;
    };
    return graph
        .add_pass<Data>(
            name, PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.fine = b.read(fine);
                d.coarse = b.write(b.create_buffer({.size = level_bytes(coarse_size, layers), .name = name}));
            },
            [pipeline, push, groups = pixel_groups(coarse_size, layers)](const Data& d, PassContext& ctx) {
                ctx.dispatch(pipeline, {d.fine, d.coarse}, push, groups);
            })
        .coarse;
}

BufferHandle add_push(graph::FrameGraph& graph, BufferHandle pulled, BufferHandle coarser, glm::uvec2 fine_size,
                      glm::uvec2 coarse_size, uint32_t layers, bool coarse_is_top, const std::string& name) {
    const shader::FieldLevelPush push{fine_size.x, fine_size.y, coarse_size.x, coarse_size.y,
                                      layers,      uint32_t(coarse_is_top), 0, 0};
    const gpu::ComputePipeline* pipeline =
        graph.compute_pipeline(passes::storage_buffers_pipeline("vbr/field_push", 3, sizeof(push)));
    struct Data {
        BufferHandle pulled, coarser, filled;
    };
    return graph
        .add_pass<Data>(
            name, PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.pulled = b.read(pulled);
                d.coarser = b.read(coarser);
                d.filled = b.write(b.create_buffer({.size = level_bytes(fine_size, layers), .name = name}));
            },
            // One invocation per 2×2 block of coarse pixels, making their (up to) 4×4 fine pixels.
            [pipeline, push, groups = pixel_groups((coarse_size + 1u) / 2u, layers)](const Data& d, PassContext& ctx) {
                ctx.dispatch(pipeline, {d.pulled, d.coarser, d.filled}, push, groups);
            })
        .filled;
}

}  // namespace

std::vector<glm::uvec2> field_levels(const FieldExtent& extent) {
    std::vector<glm::uvec2> sizes{{extent.width, extent.height}};
    while (sizes.back() != glm::uvec2(1)) sizes.push_back((sizes.back() + 1u) / 2u);
    return sizes;
}

Result<void> check_field(const FieldExtent& extent, size_t values) {
    if (extent.width == 0 || extent.height == 0 || extent.layers == 0)
        return make_error("vbr: a field needs width, height and layers of at least 1, got " +
                          std::to_string(extent.width) + "×" + std::to_string(extent.height) + "×" +
                          std::to_string(extent.layers));
    // Shader indices are 32-bit.
    if (extent.values() > size_t(UINT32_MAX))
        return make_error("vbr: a field of " + std::to_string(extent.values()) + " pixels is too large");
    if (values != extent.values())
        return make_error("vbr: a " + std::to_string(extent.width) + "×" + std::to_string(extent.height) + "×" +
                          std::to_string(extent.layers) + " field has " + std::to_string(extent.values()) +
                          " values, got " + std::to_string(values));
    return {};
}

BufferHandle add_field_extension(graph::FrameGraph& graph, BufferHandle field, const FieldExtent& extent,
                                 const std::string& name) {
    assert(check_field(extent, extent.values()).ok());
    const std::vector<glm::uvec2> sizes = field_levels(extent);
    const size_t top = sizes.size() - 1;
    std::vector<BufferHandle> pulled{field};
    for (size_t l = 1; l <= top; ++l)
        pulled.push_back(add_pull(graph, pulled[l - 1], sizes[l - 1], sizes[l], extent.layers,
                                  name + ".pull.l" + std::to_string(l)));
    if (top == 0)  // 1 × 1: the only level is its own coarsest
        return add_push(graph, field, field, sizes[0], sizes[0], extent.layers, true, name + ".push.l0");
    BufferHandle filled = pulled[top];
    for (size_t l = top; l-- > 0;)
        filled = add_push(graph, pulled[l], filled, sizes[l], sizes[l + 1], extent.layers, l + 1 == top,
                          name + ".push.l" + std::to_string(l));
    return filled;
}

}  // namespace headon::vbr
