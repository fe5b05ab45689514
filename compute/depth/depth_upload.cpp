#include "compute/depth/depth_upload.h"

#include <cstring>

namespace headon::depth {

std::vector<uint32_t> pack_depth(const Image<uint16_t>& depth_mm) {
    std::vector<uint32_t> words;
    pack_depth_words(depth_mm, words);
    return words;
}

std::vector<uint32_t> pack_rgba(const Image<glm::u8vec3>& rgb) {
    std::vector<uint32_t> words;
    pack_rgba_words(rgb, words);
    return words;
}

Result<DepthInput> add_frame_upload(graph::FrameGraph& graph, const Intrinsics& intrinsics, const Image<uint16_t>& depth_mm,
                                    const Image<glm::u8vec3>* color, bool with_color, const std::string& who,
                                    const std::string& prefix) {
    if (depth_mm.width != intrinsics.width || depth_mm.height != intrinsics.height)
        return make_error(who + ": depth frame is " + std::to_string(depth_mm.width) + "×" + std::to_string(depth_mm.height) +
                          ", the camera is " + std::to_string(intrinsics.width) + "×" + std::to_string(intrinsics.height));
    if (with_color && (!color || color->width != depth_mm.width || color->height != depth_mm.height))
        return make_error(who + ": colour frame missing or of a different size than depth");
    DepthInput input;
    input.intrinsics = intrinsics;
    const std::vector<uint32_t> raw = pack_depth(depth_mm);
    input.raw_depth = graph.upload_new_buffer(prefix + ".raw_depth", raw.data(), raw.size() * 4);
    if (with_color) {
        const std::vector<uint32_t> rgba = pack_rgba(*color);
        input.color_rgba = graph.upload_new_buffer(prefix + ".color", rgba.data(), rgba.size() * 4);
    }
    return input;
}

}  // namespace headon::depth
