#include "engine/gpu/raster_pipeline.h"

#include <tuple>

#include "engine/gpu/context.h"
#include "engine/gpu/vk_check.h"
#include "shader_registry.h"

namespace headon::gpu {

bool RasterPipelineDesc::operator<(const RasterPipelineDesc& o) const {
    return std::tie(vertex_shader, fragment_shader, bindings, push_constant_bytes, color_formats, depth_format,
                    depth_compare, depth_write, cull, topology) <
           std::tie(o.vertex_shader, o.fragment_shader, o.bindings, o.push_constant_bytes, o.color_formats,
                    o.depth_format, o.depth_compare, o.depth_write, o.cull, o.topology);
}

namespace {

Result<VkShaderModule> make_module(VkDevice device, const std::string& name) {
    std::span<const uint32_t> spirv = shaders::find(name);
    if (spirv.empty()) return make_error("shader '" + name + "' is not compiled into this binary");
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = spirv.size_bytes();
    info.pCode = spirv.data();
    VkShaderModule module = VK_NULL_HANDLE;
    HEADON_VK_OR_RETURN(vkCreateShaderModule(device, &info, nullptr, &module), "vkCreateShaderModule for " + name);
    return module;
}
}  // namespace

Result<ShaderInterface> raster_interface(const RasterPipelineDesc& desc) {
    auto vs = reflect_shader(desc.vertex_shader);
    if (!vs) return vs.error();
    auto fs = reflect_shader(desc.fragment_shader);
    if (!fs) return fs.error();
    auto merged = merge_stages(*vs, *fs);
    if (!merged) return merged.error();
    if (auto ok = check_layout(*merged, desc.bindings); !ok) return ok.error();
    return merged;
}

void destroy_raster_pipeline(VkDevice device, RasterPipeline& p) {
    if (p.pipeline) vkDestroyPipeline(device, p.pipeline, nullptr);
    if (p.layout) vkDestroyPipelineLayout(device, p.layout, nullptr);
    if (p.set_layout) vkDestroyDescriptorSetLayout(device, p.set_layout, nullptr);
    p = {};
}

Result<RasterPipeline> create_raster_pipeline(Context& context, VkPipelineCache cache, const RasterPipelineDesc& desc) {
    VkDevice device = context.device();
    auto interface = raster_interface(desc);
    if (!interface) return interface.error();
    RasterPipeline p;
    p.desc = desc;
    const std::string name = desc.vertex_shader + "+" + desc.fragment_shader;
    const VkShaderStageFlags stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;

    if (auto ok = create_push_descriptor_layouts(device, desc.bindings, stages, desc.push_constant_bytes, name,
                                                 p.set_layout, p.layout);
        !ok)
        return ok.error();

    auto vs = make_module(device, desc.vertex_shader);
    auto fs = make_module(device, desc.fragment_shader);
    if (!vs || !fs) {
        if (vs) vkDestroyShaderModule(device, *vs, nullptr);
        if (fs) vkDestroyShaderModule(device, *fs, nullptr);
        destroy_raster_pipeline(device, p);
        return !vs ? vs.error() : fs.error();
    }
    VkPipelineShaderStageCreateInfo shader_stages[2]{};
    shader_stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    shader_stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    shader_stages[0].module = *vs;
    shader_stages[0].pName = "main";
    shader_stages[1] = shader_stages[0];
    shader_stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    shader_stages[1].module = *fs;

    VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = desc.topology;
    VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = desc.cull;
    // OpenCV axes with Vulkan's y-down NDC keep the image orientation, so counter-clockwise in the
    // image is counter-clockwise in framebuffer space.
    raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = desc.depth_compare != DepthCompare::none;
    depth.depthWriteEnable = depth.depthTestEnable && desc.depth_write;
    depth.depthCompareOp = desc.depth_compare == DepthCompare::greater ? VK_COMPARE_OP_GREATER : VK_COMPARE_OP_LESS;
    std::vector<VkPipelineColorBlendAttachmentState> blends(desc.color_formats.size());
    for (auto& b : blends)
        b.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                           VK_COLOR_COMPONENT_A_BIT;
    VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend.attachmentCount = uint32_t(blends.size());
    blend.pAttachments = blends.data();
    VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = 2;
    dynamic.pDynamicStates = dynamic_states;
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = uint32_t(desc.color_formats.size());
    rendering.pColorAttachmentFormats = desc.color_formats.data();
    rendering.depthAttachmentFormat = desc.depth_format;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    info.pNext = &rendering;
    info.stageCount = 2;
    info.pStages = shader_stages;
    info.pVertexInputState = &vertex_input;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blend;
    info.pDynamicState = &dynamic;
    info.layout = p.layout;
    VkResult result = vkCreateGraphicsPipelines(device, cache, 1, &info, nullptr, &p.pipeline);
    vkDestroyShaderModule(device, *vs, nullptr);
    vkDestroyShaderModule(device, *fs, nullptr);
    if (result != VK_SUCCESS) {
        destroy_raster_pipeline(device, p);
        return vk_error("vkCreateGraphicsPipelines for " + name, result);
    }
    context.set_name(VK_OBJECT_TYPE_PIPELINE, uint64_t(p.pipeline), name);
    context.set_name(VK_OBJECT_TYPE_PIPELINE_LAYOUT, uint64_t(p.layout), name + ".layout");
    context.set_name(VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, uint64_t(p.set_layout), name + ".set_layout");
    p.interface = std::move(*interface);
    return p;
}

}  // namespace headon::gpu
