#pragma once
// glTF 2.0 binary (.glb) files through tinygltf (Debian's libtinygltf-dev), with the checks tinygltf leaves to
// its caller. tinygltf reports errors as strings and never throws from these entry points; here
// every failure is an Error that names the file (and the accessor, for data access).
//
// Writing: GlbBuilder appends typed arrays to the single binary buffer (4-byte aligned, as glTF
// requires) and makes their buffer views and accessors; write_glb_verified serialises the model,
// lets the caller check the file as written, and only then renames it into place.
// Reading: read_glb loads a file (extras kept as their original JSON text, see extras_json);
// read_accessor copies an accessor into a dense host array after checking its type, its
// component type and that every byte lies inside its buffer.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "engine/util/result.h"

namespace headon::io::gltf {

// glTF's numeric codes, named (tinygltf only has macros).
enum class ComponentType : int {
    i8 = TINYGLTF_COMPONENT_TYPE_BYTE,
    u8 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
    i16 = TINYGLTF_COMPONENT_TYPE_SHORT,
    u16 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
    u32 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
    f32 = TINYGLTF_COMPONENT_TYPE_FLOAT,
};
enum class ElementType : int {
    scalar = TINYGLTF_TYPE_SCALAR,
    vec2 = TINYGLTF_TYPE_VEC2,
    vec3 = TINYGLTF_TYPE_VEC3,
    vec4 = TINYGLTF_TYPE_VEC4,
    mat4 = TINYGLTF_TYPE_MAT4,
};
enum class ViewTarget : int { none = 0, vertices = TINYGLTF_TARGET_ARRAY_BUFFER, indices = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER };

size_t component_bytes(ComponentType type);
size_t component_count(ElementType type);

struct AccessorDesc {
    ComponentType component = ComponentType::f32;
    ElementType element = ElementType::scalar;
    size_t count = 0;
    size_t byte_offset = 0;  // inside the view
    bool normalized = false;
    std::vector<double> min, max;  // required by glTF for POSITION accessors, optional otherwise
    std::string name;
};

// Builds the one binary buffer of a .glb and its views and accessors inside a tinygltf::Model.
class GlbBuilder {
public:
    explicit GlbBuilder(tinygltf::Model& model);

    // Appends bytes as a new buffer view (4-byte aligned); stride 0 = tightly packed. Returns its index.
    int add_view(const void* bytes, size_t size, size_t byte_stride = 0, ViewTarget target = ViewTarget::none,
                 const std::string& name = {});
    template <class T>
    int add_view(const std::vector<T>& values, size_t byte_stride = 0, ViewTarget target = ViewTarget::none,
                 const std::string& name = {}) {
        return add_view(values.data(), values.size() * sizeof(T), byte_stride, target, name);
    }
    int add_accessor(int view, const AccessorDesc& desc);

private:
    tinygltf::Model& m_model;
};

// tinygltf keeps extras as its own Value tree; HeadOn builds and reads them as nlohmann JSON.
tinygltf::Value to_value(const nlohmann::json& json);

Result<tinygltf::Model> read_glb(const std::filesystem::path& path);

// The extras of the model root, parsed (an empty object when there are none).
Result<nlohmann::json> extras_json(const tinygltf::Model& model, const std::filesystem::path& path);

// Writes `model` as a .glb to PATH.tmp, calls verify(PATH.tmp) — which may re-read and check it —
// and renames it to PATH only if that succeeds; otherwise PATH.tmp is removed and PATH is left as
// it was. Returns the file's size in bytes.
Result<uint64_t> write_glb_verified(const tinygltf::Model& model, const std::filesystem::path& path,
                                    const std::function<Result<void>(const std::filesystem::path&)>& verify);

// The raw bytes of accessor `index`, element by element, checked against the expected layout.
// Sparse accessors are refused (HeadOn's files use none).
Result<std::vector<std::byte>> read_accessor_bytes(const tinygltf::Model& model, int index, ComponentType component,
                                                   ElementType element, const std::string& what);

// A sparse accessor over zeros (no base buffer view, as morph targets that move few vertices are
// stored): the indices of the elements that are not zero (ascending, u8/u16/u32 on disk) and
// their values' bytes, element by element.
struct SparseBytes {
    size_t count = 0;               // the accessor's element count
    std::vector<uint32_t> indices;  // sparse.count, ascending, each < count
    std::vector<std::byte> values;  // sparse.count elements
};
Result<SparseBytes> read_sparse_accessor_bytes(const tinygltf::Model& model, int index, ComponentType component,
                                               ElementType element, const std::string& what);

// The same as a dense array of T, where sizeof(T) must equal one element.
template <class T>
Result<std::vector<T>> read_accessor(const tinygltf::Model& model, int index, ComponentType component,
                                     ElementType element, const std::string& what) {
    if (sizeof(T) != component_bytes(component) * component_count(element))
        return make_error("accessor for " + what + ": element size does not match the host type");
    auto bytes = read_accessor_bytes(model, index, component, element, what);
    if (!bytes) return bytes.error();
    std::vector<T> out(bytes->size() / sizeof(T));
    std::memcpy(out.data(), bytes->data(), out.size() * sizeof(T));
    return out;
}

}  // namespace headon::io::gltf
