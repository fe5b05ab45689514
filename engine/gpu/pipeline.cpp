#include "engine/gpu/pipeline.h"

#include <tuple>

#include "engine/gpu/context.h"
#include "engine/gpu/raster_pipeline.h"
#include "engine/gpu/vk_check.h"
#include "shader_registry.h"

namespace headon::gpu {

bool ComputePipelineDesc::operator<(const ComputePipelineDesc& o) const {
    return std::tie(shader, bindings, specialization, push_constant_bytes) <
           std::tie(o.shader, o.bindings, o.specialization, o.push_constant_bytes);
}

Result<ShaderInterface> compute_interface(const ComputePipelineDesc& desc) {
    auto reflected = reflect_shader(desc.shader);
    if (!reflected) return reflected.error();
    if (auto ok = check_layout(*reflected, desc.bindings); !ok) return ok.error();
    return reflected;
}

Result<void> create_push_descriptor_layouts(VkDevice device, const std::vector<BindingKind>& kinds,
                                            VkShaderStageFlags stages, uint32_t push_constant_bytes,
                                            const std::string& name, VkDescriptorSetLayout& set_layout,
                                            VkPipelineLayout& layout) {
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (uint32_t i = 0; i < kinds.size(); ++i) bindings.push_back({i, descriptor_type(kinds[i]), 1, stages, nullptr});
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
    set_info.bindingCount = uint32_t(bindings.size());
    set_info.pBindings = bindings.data();
    HEADON_VK_OR_RETURN(vkCreateDescriptorSetLayout(device, &set_info, nullptr, &set_layout),
                        "vkCreateDescriptorSetLayout for " + name);
    VkPushConstantRange push{stages, 0, push_constant_bytes};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout;
    layout_info.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
    layout_info.pPushConstantRanges = &push;
    if (VkResult r = vkCreatePipelineLayout(device, &layout_info, nullptr, &layout); r != VK_SUCCESS) {
        vkDestroyDescriptorSetLayout(device, set_layout, nullptr);
        set_layout = VK_NULL_HANDLE;
        return vk_error("vkCreatePipelineLayout for " + name, r);
    }
    return {};
}

PipelineCache::PipelineCache(Context& context) : m_context(context) {
    VkPipelineCacheCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
    vkCreatePipelineCache(context.device(), &info, nullptr, &m_cache);
}

PipelineCache::~PipelineCache() {
    VkDevice device = m_context.device();
    for (auto& [desc, p] : m_compute) {
        vkDestroyPipeline(device, p->pipeline, nullptr);
        vkDestroyPipelineLayout(device, p->layout, nullptr);
        vkDestroyDescriptorSetLayout(device, p->set_layout, nullptr);
    }
    for (auto& p : m_raster) destroy_raster_pipeline(device, *p);
    if (m_sampler) vkDestroySampler(device, m_sampler, nullptr);
    if (m_cache) vkDestroyPipelineCache(device, m_cache, nullptr);
}

Result<const ComputePipeline*> PipelineCache::compute(const ComputePipelineDesc& desc) {
    if (auto it = m_compute.find(desc); it != m_compute.end()) return static_cast<const ComputePipeline*>(it->second.get());
    auto interface = compute_interface(desc);
    if (!interface) return interface.error();
    std::span<const uint32_t> spirv = shaders::find(desc.shader);
    VkDevice device = m_context.device();
    auto pipeline = std::make_unique<ComputePipeline>();
    pipeline->desc = desc;
    pipeline->interface = std::move(*interface);

    if (auto ok = create_push_descriptor_layouts(device, desc.bindings, VK_SHADER_STAGE_COMPUTE_BIT,
                                                 desc.push_constant_bytes, desc.shader, pipeline->set_layout,
                                                 pipeline->layout);
        !ok)
        return ok.error();

    VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    module_info.codeSize = spirv.size_bytes();
    module_info.pCode = spirv.data();
    VkShaderModule module = VK_NULL_HANDLE;
    HEADON_VK_OR_RETURN(vkCreateShaderModule(device, &module_info, nullptr, &module),
                        "vkCreateShaderModule for " + desc.shader);

    std::vector<VkSpecializationMapEntry> entries;
    for (uint32_t i = 0; i < desc.specialization.size(); ++i)
        entries.push_back({i, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t)});
    VkSpecializationInfo spec{uint32_t(entries.size()), entries.data(), desc.specialization.size() * sizeof(uint32_t),
                              desc.specialization.data()};
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module;
    info.stage.pName = "main";
    info.stage.pSpecializationInfo = entries.empty() ? nullptr : &spec;
    info.layout = pipeline->layout;
    VkResult result = vkCreateComputePipelines(device, m_cache, 1, &info, nullptr, &pipeline->pipeline);
    vkDestroyShaderModule(device, module, nullptr);
    if (result != VK_SUCCESS) return vk_error("vkCreateComputePipelines for " + desc.shader, result);
    m_context.set_name(VK_OBJECT_TYPE_PIPELINE, uint64_t(pipeline->pipeline), desc.shader);
    m_context.set_name(VK_OBJECT_TYPE_PIPELINE_LAYOUT, uint64_t(pipeline->layout), desc.shader + ".layout");
    m_context.set_name(VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, uint64_t(pipeline->set_layout), desc.shader + ".set_layout");
    auto* raw = pipeline.get();
    m_compute.emplace(desc, std::move(pipeline));
    return static_cast<const ComputePipeline*>(raw);
}

Result<const RasterPipeline*> PipelineCache::raster(const RasterPipelineDesc& desc) {
    for (const auto& p : m_raster)
        if (!(p->desc < desc) && !(desc < p->desc)) return static_cast<const RasterPipeline*>(p.get());
    auto created = create_raster_pipeline(m_context, m_cache, desc);
    if (!created) return created.error();
    m_raster.push_back(std::make_unique<RasterPipeline>(std::move(*created)));
    return static_cast<const RasterPipeline*>(m_raster.back().get());
}

VkSampler PipelineCache::linear_clamp_sampler() {
    if (!m_sampler) {
        VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
        info.magFilter = info.minFilter = VK_FILTER_LINEAR;
        info.addressModeU = info.addressModeV = info.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
        HEADON_VK_OR_ABORT(vkCreateSampler(m_context.device(), &info, nullptr, &m_sampler));
        m_context.set_name(VK_OBJECT_TYPE_SAMPLER, uint64_t(m_sampler), "sampler.linear_clamp");
    }
    return m_sampler;
}

}  // namespace headon::gpu
