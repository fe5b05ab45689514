#include "engine/capture/frame_upload.h"

#include "engine/util/pixel_packing.h"

namespace headon::capture {

Result<FrameUploader> FrameUploader::create(gpu::Context* context, const SourceInfo& info) {
    FrameUploader u;
    u.m_info = info;
    u.m_virtual = context == nullptr;
    if (!context) return u;
    if (info.has_depth) {
        const VkDeviceSize bytes = (VkDeviceSize(info.depth_width) * VkDeviceSize(info.depth_height) + 1) / 2 * 4;
        auto b = gpu::Buffer::create(*context, {.size = bytes, .name = "capture.depth"});
        if (!b) return b.error();
        u.m_depth = std::move(*b);
    }
    if (info.has_color) {
        const VkDeviceSize bytes = VkDeviceSize(info.color_width) * VkDeviceSize(info.color_height) * 4;
        auto b = gpu::Buffer::create(*context, {.size = bytes, .name = "capture.color"});
        if (!b) return b.error();
        u.m_color = std::move(*b);
    }
    return u;
}

Result<UploadedFrame> FrameUploader::add_upload(graph::FrameGraph& graph, const CapturedFrame& frame) {
    UploadedFrame out;
    if (frame.depth && m_info.has_depth) {
        const Image<uint16_t>& d = frame.depth->depth;
        if (d.width != m_info.depth_width || d.height != m_info.depth_height)
            return make_error(m_info.spec + ": depth frame is " + std::to_string(d.width) + "x" + std::to_string(d.height) +
                              ", the stream is " + std::to_string(m_info.depth_width) + "x" + std::to_string(m_info.depth_height));
        pack_depth_words(d, m_depth_words);
        const size_t bytes = m_depth_words.size() * 4;
        auto target = m_virtual ? graph.import_virtual_buffer("capture.depth", bytes) : graph.import_buffer("capture.depth", m_depth);
        out.depth = graph.add_upload("capture.upload.depth", target, m_depth_words.data(), bytes);
    }
    if (frame.color && m_info.has_color) {
        const Image<glm::u8vec3>& c = frame.color->rgb;
        if (c.width != m_info.color_width || c.height != m_info.color_height)
            return make_error(m_info.spec + ": colour frame is " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                              ", the stream is " + std::to_string(m_info.color_width) + "x" + std::to_string(m_info.color_height));
        pack_rgba_words(c, m_color_words);
        const size_t bytes = m_color_words.size() * 4;
        auto target = m_virtual ? graph.import_virtual_buffer("capture.color", bytes) : graph.import_buffer("capture.color", m_color);
        out.color = graph.add_upload("capture.upload.color", target, m_color_words.data(), bytes);
    }
    return out;
}

}  // namespace headon::capture
