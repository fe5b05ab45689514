#pragma once
// The descriptor bindings a shader declares, read from its SPIR-V with SPIRV-Cross: the kind of
// each binding, its GLSL name, and whether the shader reads or writes through it. Pipelines carry
// it (engine/gpu/pipeline.h) so the frame graph can check, at compile(), that a dispatch binds as
// many handles as the shader has bindings and that what each pass declared in setup (read-only or
// written) is what the shader does with that binding. Needs no device: it is taken from the SPIR-V
// embedded in the binary (glsl/ → shader_registry).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "engine/util/result.h"

namespace headon::gpu {

// The descriptor types HeadOn's push-descriptor layouts use (binding i of set 0 = bindings[i]).
enum class BindingKind : uint8_t { storage_buffer, uniform_buffer, storage_image, sampled_image };
VkDescriptorType descriptor_type(BindingKind kind);
const char* binding_kind_name(BindingKind kind);

struct ShaderBinding {
    uint32_t set = 0, binding = 0;
    BindingKind kind = BindingKind::storage_buffer;
    std::string name;     // the GLSL block name (`buffer Keys {…}` → "Keys"), else the variable's
    bool used = true;     // statically used by the entry point
    // What the shader may do through it, from the declaration: `readonly` storage, uniform buffers
    // and samplers only read; `writeonly` storage only writes; plain storage reads and writes.
    bool reads = true;
    bool writes = false;
};

struct ShaderInterface {
    std::string shader;                  // "<stage>/<name>", or "vs+fs" for a raster pipeline
    std::vector<ShaderBinding> bindings; // sorted by (set, binding)

    const ShaderBinding* find(uint32_t set, uint32_t binding) const;
};

// Reflects one SPIR-V module. Errors: SPIR-V SPIRV-Cross cannot parse, a descriptor array, a
// descriptor type the layouts have no BindingKind for. `named`, if given, is the same shader
// compiled without optimisation (which strips OpName): binding names are taken from it.
Result<ShaderInterface> reflect_spirv(std::span<const uint32_t> spirv, const std::string& shader,
                                      std::span<const uint32_t> named = {});
// Reflects an embedded shader ("<stage>/<name>"), named from its unoptimised copy; an error when
// it is not compiled in.
Result<ShaderInterface> reflect_shader(const std::string& shader);
// One interface for stages sharing a layout (vertex + fragment): a binding used by either stage
// reads or writes if either stage does. Error: one binding declared as two kinds.
Result<ShaderInterface> merge_stages(const ShaderInterface& a, const ShaderInterface& b);
// Checks a push-descriptor layout (binding i of set 0 = layout[i]) against the shader: every
// shader binding must be in set 0, inside the layout and of the layout's kind. A layout binding
// the shader does not declare is allowed (nothing reads or writes it).
Result<void> check_layout(const ShaderInterface& shader, const std::vector<BindingKind>& layout);

}  // namespace headon::gpu
