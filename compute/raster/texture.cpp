#include "compute/raster/texture.h"

#include "compute/common/gpu_run.h"
#include "compute/raster/raster_passes.h"

namespace headon::raster {

std::vector<uint32_t> pack_rgba8(const Image<glm::u8vec4>& texels) {
    std::vector<uint32_t> words(texels.pixels.size());
    for (size_t i = 0; i < words.size(); ++i) {
        const glm::u8vec4 c = texels.pixels[i];
        words[i] = uint32_t(c.r) | uint32_t(c.g) << 8 | uint32_t(c.b) << 16 | uint32_t(c.a) << 24;
    }
    return words;
}

Result<Texture> Texture::create(gpu::Context& context, const Image<glm::u8vec4>& texels, const std::string& name) {
    if (texels.empty()) return make_error("texture '" + name + "' is empty");
    Texture texture;
    texture.m_name = name;
    auto image = gpu::Image::create(context, {.width = uint32_t(texels.width),
                                              .height = uint32_t(texels.height),
                                              .format = VK_FORMAT_R8G8B8A8_UNORM,
                                              .usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                                              .name = name});
    if (!image) return image.error();
    texture.m_image = std::move(*image);
    const std::vector<uint32_t> words = pack_rgba8(texels);
    graph::TransientPool pool(context);  // its own, so the staging memory goes with it
    auto uploaded = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
        (void)add_texture_upload(graph, texture.import(graph), texture.width(), texture.height(), words);
    });
    if (!uploaded) return make_error("texture '" + name + "': upload failed: " + uploaded.error().reason);
    return texture;
}

}  // namespace headon::raster
