#include "engine/gpu/shader_interface.h"

#include <algorithm>
#include <exception>
#include <tuple>
#include <unordered_set>

#include <spirv_cross/spirv_cross.hpp>

#include "shader_registry.h"

namespace headon::gpu {

VkDescriptorType descriptor_type(BindingKind kind) {
    switch (kind) {
        case BindingKind::storage_buffer: return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        case BindingKind::uniform_buffer: return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        case BindingKind::storage_image: return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
        case BindingKind::sampled_image: return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    }
    return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

const char* binding_kind_name(BindingKind kind) {
    switch (kind) {
        case BindingKind::storage_buffer: return "storage buffer";
        case BindingKind::uniform_buffer: return "uniform buffer";
        case BindingKind::storage_image: return "storage image";
        case BindingKind::sampled_image: return "sampled image";
    }
    return "?";
}

const ShaderBinding* ShaderInterface::find(uint32_t set, uint32_t binding) const {
    for (const ShaderBinding& b : bindings)
        if (b.set == set && b.binding == binding) return &b;
    return nullptr;
}

namespace {
std::string where(const ShaderBinding& b) {
    return "set " + std::to_string(b.set) + " binding " + std::to_string(b.binding) +
           (b.name.empty() ? std::string() : " ('" + b.name + "')");
}

void sort_bindings(std::vector<ShaderBinding>& bindings) {
    std::sort(bindings.begin(), bindings.end(), [](const ShaderBinding& x, const ShaderBinding& y) {
        return std::tie(x.set, x.binding) < std::tie(y.set, y.binding);
    });
}
}  // namespace

Result<ShaderInterface> reflect_spirv(std::span<const uint32_t> spirv, const std::string& shader,
                                      std::span<const uint32_t> named) {
    ShaderInterface out;
    out.shader = shader;
    try {
        spirv_cross::Compiler compiler(spirv.data(), spirv.size());
        const spirv_cross::ShaderResources resources = compiler.get_shader_resources();
        const auto active = compiler.get_active_interface_variables();
        std::string error;
        auto add = [&](const spirv_cross::SmallVector<spirv_cross::Resource>& list, BindingKind kind) {
            for (const spirv_cross::Resource& r : list) {
                ShaderBinding b;
                b.set = compiler.get_decoration(r.id, spv::DecorationDescriptorSet);
                b.binding = compiler.get_decoration(r.id, spv::DecorationBinding);
                b.kind = kind;
                b.name = r.name.empty() ? compiler.get_name(r.id) : r.name;
                b.used = active.count(r.id) != 0;
                if (!compiler.get_type(r.type_id).array.empty() && error.empty())
                    error = shader + ": " + where(b) + " is an array of descriptors, which HeadOn's layouts do not have";
                if (kind == BindingKind::storage_buffer || kind == BindingKind::storage_image) {
                    // glslang puts readonly/writeonly on every member of a block; SPIRV-Cross
                    // folds decorations all members share into the block's flags.
                    const spirv_cross::Bitset flags = kind == BindingKind::storage_buffer
                                                          ? compiler.get_buffer_block_flags(r.id)
                                                          : compiler.get_decoration_bitset(r.id);
                    b.reads = !flags.get(spv::DecorationNonReadable);
                    b.writes = !flags.get(spv::DecorationNonWritable);
                } else {
                    b.reads = true;
                    b.writes = false;
                }
                if (!b.used) b.reads = b.writes = false;
                out.bindings.push_back(std::move(b));
            }
        };
        add(resources.storage_buffers, BindingKind::storage_buffer);
        add(resources.uniform_buffers, BindingKind::uniform_buffer);
        add(resources.storage_images, BindingKind::storage_image);
        add(resources.sampled_images, BindingKind::sampled_image);
        if (!error.empty()) return make_error(error);
        auto unsupported = [&](const spirv_cross::SmallVector<spirv_cross::Resource>& list, const char* what) {
            if (!list.empty() && error.empty())
                error = shader + ": '" + list.front().name + "' is a " + what +
                        ", which HeadOn's push-descriptor layouts do not have";
        };
        unsupported(resources.separate_images, "separate image");
        unsupported(resources.separate_samplers, "separate sampler");
        unsupported(resources.subpass_inputs, "subpass input");
        unsupported(resources.atomic_counters, "atomic counter");
        unsupported(resources.acceleration_structures, "acceleration structure");
        if (!error.empty()) return make_error(error);
    } catch (const std::exception& e) {
        return make_error(shader + ": SPIR-V reflection failed: " + e.what());
    }
    sort_bindings(out.bindings);
    for (size_t i = 1; i < out.bindings.size(); ++i)
        if (out.bindings[i].set == out.bindings[i - 1].set && out.bindings[i].binding == out.bindings[i - 1].binding)
            return make_error(shader + ": " + where(out.bindings[i]) + " and '" + out.bindings[i - 1].name +
                              "' share one binding");
    if (!named.empty()) {
        auto names = reflect_spirv(named, shader);
        if (!names) return names.error();
        for (ShaderBinding& b : out.bindings)
            if (const ShaderBinding* n = names->find(b.set, b.binding); n && !n->name.empty()) b.name = n->name;
    }
    return out;
}

Result<ShaderInterface> reflect_shader(const std::string& shader) {
    std::span<const uint32_t> spirv = shaders::find(shader);
    if (spirv.empty()) return make_error("shader '" + shader + "' is not compiled into this binary");
    return reflect_spirv(spirv, shader, shaders::find_named(shader));
}

Result<ShaderInterface> merge_stages(const ShaderInterface& a, const ShaderInterface& b) {
    ShaderInterface out = a;
    out.shader = a.shader + "+" + b.shader;
    for (const ShaderBinding& other : b.bindings) {
        auto it = std::find_if(out.bindings.begin(), out.bindings.end(), [&](const ShaderBinding& x) {
            return x.set == other.set && x.binding == other.binding;
        });
        if (it == out.bindings.end()) {
            out.bindings.push_back(other);
            continue;
        }
        if (it->kind != other.kind)
            return make_error(out.shader + ": " + where(other) + " is a " + binding_kind_name(other.kind) + " in " +
                              b.shader + " but a " + binding_kind_name(it->kind) + " ('" + it->name + "') in " +
                              a.shader);
        if (!it->used && other.used) it->name = other.name;
        it->used = it->used || other.used;
        it->reads = it->reads || other.reads;
        it->writes = it->writes || other.writes;
    }
    sort_bindings(out.bindings);
    return out;
}

Result<void> check_layout(const ShaderInterface& shader, const std::vector<BindingKind>& layout) {
    for (const ShaderBinding& b : shader.bindings) {
        if (b.set != 0)
            return make_error(shader.shader + ": " + where(b) + " is outside set 0, the only (push-descriptor) set");
        if (b.binding >= layout.size())
            return make_error(shader.shader + ": " + where(b) + " is beyond the pipeline layout's " +
                              std::to_string(layout.size()) + " bindings");
        if (layout[b.binding] != b.kind)
            return make_error(shader.shader + ": " + where(b) + " is a " + binding_kind_name(b.kind) +
                              " in the shader but a " + binding_kind_name(layout[b.binding]) + " in the layout");
    }
    return {};
}

}  // namespace headon::gpu
