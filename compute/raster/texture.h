#pragma once
// A persistent RGBA8 texture for the raster pass (MeshRasterInput::albedo): uploaded once at
// creation (a one-off graph run through add_texture_upload), then imported into every frame and
// only sampled, so a frame pays nothing for it.
#include <cstdint>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

#include "engine/gpu/context.h"
#include "engine/gpu/resources.h"
#include "engine/graph/frame_graph.h"
#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::raster {

// Packs RGBA texels as the upload pass reads them: R in the low byte.
std::vector<uint32_t> pack_rgba8(const Image<glm::u8vec4>& texels);

class Texture {
public:
    Texture() = default;
    // Errors: an empty image, a failed allocation or upload.
    static Result<Texture> create(gpu::Context& context, const Image<glm::u8vec4>& texels, const std::string& name);
    graph::ImageHandle import(graph::FrameGraph& graph) { return graph.import_image(m_name, m_image); }
    uint32_t width() const { return m_image.desc().width; }
    uint32_t height() const { return m_image.desc().height; }

private:
    gpu::Image m_image;
    std::string m_name;
};

}  // namespace headon::raster
