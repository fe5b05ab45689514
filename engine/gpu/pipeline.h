#pragma once
// Compute pipelines built from embedded SPIR-V (glsl/ → shader_registry), cached by their full
// description. Descriptors are pushed (VK_KHR_push_descriptor), so there are no descriptor pools
// or sets to manage per frame: a dispatch names its buffers and the pipeline layout says what
// each binding is.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "engine/gpu/shader_interface.h"
#include "engine/util/result.h"

namespace headon::gpu {

class Context;

// The push-descriptor set layout (binding i = bindings[i]) and the pipeline layout with one push
// constant range, as every HeadOn pipeline uses them. On failure nothing is left to destroy.
Result<void> create_push_descriptor_layouts(VkDevice device, const std::vector<BindingKind>& bindings,
                                            VkShaderStageFlags stages, uint32_t push_constant_bytes,
                                            const std::string& name, VkDescriptorSetLayout& set_layout,
                                            VkPipelineLayout& layout);

struct ComputePipelineDesc {
    std::string shader;                   // "<stage>/<name>", e.g. "depth/bilateral"
    std::vector<BindingKind> bindings;    // binding i of set 0
    std::vector<uint32_t> specialization; // constant_id i = specialization[i] (32-bit values)
    uint32_t push_constant_bytes = 0;

    bool operator<(const ComputePipelineDesc& other) const;
};

// The shader's bindings (reflected from its embedded SPIR-V), checked against desc.bindings.
// Needs no device. Errors: the shader is not compiled in, or its bindings disagree with the layout.
Result<ShaderInterface> compute_interface(const ComputePipelineDesc& desc);

struct RasterPipeline;
struct RasterPipelineDesc;

// Vulkan objects are null in a description-only pipeline (FrameGraph without a context).
struct ComputePipeline {
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    ComputePipelineDesc desc;
    ShaderInterface interface;  // compute_interface(desc)
};

class PipelineCache {
public:
    explicit PipelineCache(Context& context);
    ~PipelineCache();
    PipelineCache(const PipelineCache&) = delete;
    PipelineCache& operator=(const PipelineCache&) = delete;

    // Built once per distinct description; the pointer stays valid for the cache's lifetime.
    Result<const ComputePipeline*> compute(const ComputePipelineDesc& desc);
    // Graphics pipelines for dynamic rendering (raster_pipeline.h), cached the same way.
    Result<const RasterPipeline*> raster(const RasterPipelineDesc& desc);

    VkSampler linear_clamp_sampler();

private:
    Context& m_context;
    std::map<ComputePipelineDesc, std::unique_ptr<ComputePipeline>> m_compute;
    std::vector<std::unique_ptr<RasterPipeline>> m_raster;  // linear search: a handful per process
    VkPipelineCache m_cache = VK_NULL_HANDLE;
    VkSampler m_sampler = VK_NULL_HANDLE;
};

}  // namespace headon::gpu
