// PassContext's raster helpers (dynamic rendering) and image-to-buffer copies. The barriers and
// layout transitions into the attachment layouts come from the declarations, like every other
// access; these functions only record the rendering scope and the draws.
#include <algorithm>
#include <cstdio>
#include <string>

#include "engine/gpu/context.h"
#include "engine/graph/frame_graph.h"

namespace headon::graph {

namespace {
uint32_t texel_bytes(VkFormat format) {
    switch (format) {
        case VK_FORMAT_R8_UNORM: case VK_FORMAT_R8_UINT: return 1;
        case VK_FORMAT_R16_UNORM: case VK_FORMAT_R16_UINT: case VK_FORMAT_R16_SFLOAT: case VK_FORMAT_D16_UNORM: return 2;
        case VK_FORMAT_R8G8B8A8_UNORM: case VK_FORMAT_R8G8B8A8_SRGB: case VK_FORMAT_B8G8R8A8_UNORM:
        case VK_FORMAT_R32_SFLOAT: case VK_FORMAT_R32_UINT: case VK_FORMAT_R32_SINT: case VK_FORMAT_D32_SFLOAT:
        case VK_FORMAT_R16G16_SFLOAT: return 4;
        case VK_FORMAT_R32G32_SFLOAT: case VK_FORMAT_R32G32_UINT: case VK_FORMAT_R16G16B16A16_SFLOAT: return 8;
        case VK_FORMAT_R32G32B32A32_SFLOAT: case VK_FORMAT_R32G32B32A32_UINT: return 16;
        default: return 0;
    }
}
}  // namespace

const gpu::RasterPipeline* FrameGraph::raster_pipeline(const gpu::RasterPipelineDesc& desc) {
    if (!m_context) {
        for (const auto& p : m_described_raster)
            if (!(p->desc < desc) && !(desc < p->desc)) return p.get();
        auto interface = gpu::raster_interface(desc);
        if (!interface) {
            std::fprintf(stderr, "headon: fatal: %s\n", interface.error().reason.c_str());
            std::abort();
        }
        auto described = std::make_unique<gpu::RasterPipeline>();
        described->desc = desc;
        described->interface = std::move(*interface);
        m_described_raster.push_back(std::move(described));
        return m_described_raster.back().get();
    }
    auto pipeline = m_context->pipelines().raster(desc);
    if (!pipeline) {
        std::fprintf(stderr, "headon: fatal: %s\n", pipeline.error().reason.c_str());
        std::abort();
    }
    return *pipeline;
}

bool PassContext::check_declared_as(uint32_t index, uint32_t version, Access access) {
    if (!check_declared(index, version, true)) return false;
    for (const auto& use : m_graph.m_passes[m_pass]->uses)
        if (use.resource == index && use.version == version && use.access == access) return true;
    std::string message = "pass '" + pass_name() + "' renders to image '" + m_graph.m_resources[index].name +
                          "' without declaring it as " + access_name(access);
    if (dry_run()) {
        m_graph.fail(message);
        return false;
    }
    fatal(message);
}

void PassContext::begin_rendering(std::initializer_list<ColorAttachment> colors, DepthAttachment depth) {
    // Misuse is found by compile()'s dry run; recording never gets that far.
    if (m_graph.m_passes[m_pass]->kind != PassKind::raster || m_rendering) {
        std::string message = "pass '" + pass_name() + "' " +
                              (m_rendering ? "begins rendering twice" : "begins rendering but is not a raster pass");
        if (!dry_run()) fatal(message);
        m_graph.fail(message);
        m_rendering = true;
        return;
    }
    // A write returns the next version: attachments are named by the handle the write returned.
    bool ok = true;
    for (const auto& c : colors) ok = check_declared_as(c.image.index, c.image.version, Access::color_attachment) && ok;
    if (depth.image.valid())
        ok = check_declared_as(depth.image.index, depth.image.version, Access::depth_attachment) && ok;
    m_rendering = true;
    if (!ok || dry_run()) return;

    std::vector<VkRenderingAttachmentInfo> color_infos;
    VkExtent2D extent{0, 0};
    auto note_extent = [&](const gpu::ImageDesc& d) {
        if (extent.width == 0) extent = {d.width, d.height};
        else if (extent.width != d.width || extent.height != d.height)
            fatal("pass '" + pass_name() + "' renders to attachments of different sizes");
    };
    for (const auto& c : colors) {
        gpu::Image* image = m_graph.m_resources[c.image.index].image_object;
        note_extent(image->desc());
        VkRenderingAttachmentInfo info{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        info.imageView = image->view();
        info.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        info.loadOp = c.load ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_CLEAR;
        info.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        info.clearValue.color = c.clear;
        color_infos.push_back(info);
    }
    VkRenderingAttachmentInfo depth_info{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    if (depth.image.valid()) {
        gpu::Image* image = m_graph.m_resources[depth.image.index].image_object;
        note_extent(image->desc());
        depth_info.imageView = image->view();
        depth_info.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        depth_info.loadOp = depth.load ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_CLEAR;
        depth_info.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        depth_info.clearValue.depthStencil = {depth.clear, 0};
    }
    if (extent.width == 0) fatal("pass '" + pass_name() + "' begins rendering without attachments");
    m_render_extent = extent;
    VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = {{0, 0}, extent};
    rendering.layerCount = 1;
    rendering.colorAttachmentCount = uint32_t(color_infos.size());
    rendering.pColorAttachments = color_infos.data();
    rendering.pDepthAttachment = depth.image.valid() ? &depth_info : nullptr;
    vkCmdBeginRendering(m_cmd, &rendering);
    // The whole target; y is not flipped: Vulkan's y-down framebuffer matches image rows.
    VkViewport viewport{0, 0, float(extent.width), float(extent.height), 0.0f, 1.0f};
    VkRect2D scissor{{0, 0}, extent};
    vkCmdSetViewport(m_cmd, 0, 1, &viewport);
    vkCmdSetScissor(m_cmd, 0, 1, &scissor);
}

void PassContext::draw(const gpu::RasterPipeline* pipeline, std::initializer_list<Binding> bindings,
                       const void* push_constants, uint32_t push_bytes, uint32_t vertex_count,
                       uint32_t instance_count) {
    if (!m_rendering) {
        std::string message = "pass '" + pass_name() + "' draws outside begin_rendering/end_rendering";
        if (!dry_run()) fatal(message);
        m_graph.fail(message);
        return;
    }
    bool ok = true;
    for (const Binding& b : bindings) ok = check_declared(b.index, b.version, b.kind == Binding::Kind::image) && ok;
    if (ok && pipeline)
        ok = check_bindings(pipeline->interface.shader, pipeline->desc.bindings, pipeline->interface, bindings);
    if (!ok || dry_run()) return;
    if (!pipeline) fatal("pass '" + pass_name() + "' draws without a pipeline");
    vkCmdBindPipeline(m_cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline->pipeline);
    push_bindings(VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline->layout, pipeline->desc.bindings, bindings);
    if (push_bytes)
        vkCmdPushConstants(m_cmd, pipeline->layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           push_bytes, push_constants);
    vkCmdDraw(m_cmd, vertex_count, instance_count, 0, 0);
}

void PassContext::end_rendering() {
    if (!m_rendering) {
        std::string message = "pass '" + pass_name() + "' ends rendering it did not begin";
        if (!dry_run()) fatal(message);
        m_graph.fail(message);
        return;
    }
    m_rendering = false;
    if (!dry_run()) vkCmdEndRendering(m_cmd);
}

void PassContext::copy_image_to_buffer(ImageHandle src, BufferHandle dst) {
    bool ok = check_declared_as(src.index, src.version, Access::transfer_read);
    ok = check_declared(dst.index, dst.version, false) && ok;
    if (!ok || dry_run()) return;
    gpu::Image* image = m_graph.m_resources[src.index].image_object;
    VkBufferImageCopy region{};
    region.imageSubresource = {image->aspect(), 0, 0, 1};
    region.imageExtent = {image->desc().width, image->desc().height, 1};
    vkCmdCopyImageToBuffer(m_cmd, image->handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           m_graph.m_resources[dst.index].buffer->handle(), 1, &region);
}

BufferHandle FrameGraph::copy_image_to_new_buffer(const std::string& name, ImageHandle image) {
    struct Data {
        ImageHandle src;
        BufferHandle dst;
    };
    const gpu::ImageDesc* desc = image.valid() && image.index < m_resources.size()
                                     ? &m_resources[image.index].image_desc : nullptr;
    uint32_t bytes = desc ? texel_bytes(desc->format) : 0;
    if (desc && bytes == 0) fail("copy '" + name + "': unsupported image format of '" + desc->name + "'");
    VkDeviceSize size = desc ? VkDeviceSize(desc->width) * desc->height * std::max(bytes, 1u) : 4;
    return add_pass<Data>(
               name, PassKind::transfer,
               [&](PassBuilder& b, Data& d) {
                   d.src = b.read(image, Access::transfer_read);
                   d.dst = b.write(b.create_buffer({.size = size, .name = name}), Access::transfer_write);
               },
               [](const Data& d, PassContext& ctx) { ctx.copy_image_to_buffer(d.src, d.dst); })
        .dst;
}

}  // namespace headon::graph
