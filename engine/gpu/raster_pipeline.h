#pragma once
// Graphics pipelines for dynamic rendering (core in Vulkan 1.3): no render passes or framebuffers,
// the attachment formats are part of the pipeline description instead. Geometry comes from
// storage buffers read in the vertex shader through gl_VertexIndex (push descriptors, like compute),
// so there is no vertex input state and meshes of any layout can be drawn with one pipeline.
// Viewport and scissor are dynamic so one pipeline serves every target size.
#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "engine/gpu/pipeline.h"
#include "engine/util/result.h"

namespace headon::gpu {

class Context;

enum class DepthCompare : uint8_t { none, less, greater };  // greater: reversed depth

struct RasterPipelineDesc {
    std::string vertex_shader;              // "<stage>/<name>", e.g. "raster/mesh_vs"
    std::string fragment_shader;            // "raster/mesh_fs"
    std::vector<BindingKind> bindings;      // set 0, visible to both stages
    uint32_t push_constant_bytes = 0;       // one range, visible to both stages
    std::vector<VkFormat> color_formats;    // colour attachment i = fragment output location i
    VkFormat depth_format = VK_FORMAT_UNDEFINED;
    DepthCompare depth_compare = DepthCompare::none;
    bool depth_write = true;
    VkCullModeFlags cull = VK_CULL_MODE_NONE;  // mesh winding is not assumed
    VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;

    bool operator<(const RasterPipelineDesc& other) const;
};

// Both stages' bindings (reflected from the embedded SPIR-V, merged), checked against
// desc.bindings. Needs no device. Errors: a shader not compiled in, bindings that disagree.
Result<ShaderInterface> raster_interface(const RasterPipelineDesc& desc);

// Vulkan objects are null in a description-only pipeline (FrameGraph without a context).
struct RasterPipeline {
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    RasterPipelineDesc desc;
    ShaderInterface interface;  // raster_interface(desc)
};

// Builds one pipeline (PipelineCache::raster caches them). Errors: a shader missing from the
// binary, a Vulkan failure.
Result<RasterPipeline> create_raster_pipeline(Context& context, VkPipelineCache cache, const RasterPipelineDesc& desc);
void destroy_raster_pipeline(VkDevice device, RasterPipeline& pipeline);

}  // namespace headon::gpu
