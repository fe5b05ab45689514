#include "engine/io/gltf_model.h"

#include <fstream>
#include <system_error>

#include "engine/util/quoted.h"

namespace headon::io::gltf {

size_t component_bytes(ComponentType type) {
    switch (type) {
        case ComponentType::i8:
        case ComponentType::u8: return 1;
        case ComponentType::i16:
        case ComponentType::u16: return 2;
        case ComponentType::u32:
        case ComponentType::f32: return 4;
    }
    return 0;
}

size_t component_count(ElementType type) {
    switch (type) {
        case ElementType::scalar: return 1;
        case ElementType::vec2: return 2;
        case ElementType::vec3: return 3;
        case ElementType::vec4: return 4;
        case ElementType::mat4: return 16;
    }
    return 0;
}

GlbBuilder::GlbBuilder(tinygltf::Model& model) : m_model(model) {
    if (m_model.buffers.empty()) m_model.buffers.emplace_back();  // no uri: the .glb's BIN chunk
}

int GlbBuilder::add_view(const void* bytes, size_t size, size_t byte_stride, ViewTarget target,
                         const std::string& name) {
    std::vector<unsigned char>& data = m_model.buffers[0].data;
    data.resize((data.size() + 3) & ~size_t(3), 0);  // every view starts 4-byte aligned
    tinygltf::BufferView view;
    view.name = name;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = size;
    view.byteStride = byte_stride;
    view.target = int(target);
    const auto* begin = static_cast<const unsigned char*>(bytes);
    data.insert(data.end(), begin, begin + size);
    m_model.bufferViews.push_back(std::move(view));
    return int(m_model.bufferViews.size() - 1);
}

int GlbBuilder::add_accessor(int view, const AccessorDesc& desc) {
    tinygltf::Accessor accessor;
    accessor.name = desc.name;
    accessor.bufferView = view;
    accessor.byteOffset = desc.byte_offset;
    accessor.normalized = desc.normalized;
    accessor.componentType = int(desc.component);
    accessor.type = int(desc.element);
    accessor.count = desc.count;
    accessor.minValues = desc.min;
    accessor.maxValues = desc.max;
    m_model.accessors.push_back(std::move(accessor));
    return int(m_model.accessors.size() - 1);
}

tinygltf::Value to_value(const nlohmann::json& json) {
    switch (json.type()) {
        case nlohmann::json::value_t::null: return tinygltf::Value();
        case nlohmann::json::value_t::boolean: return tinygltf::Value(json.get<bool>());
        case nlohmann::json::value_t::number_integer:
        case nlohmann::json::value_t::number_unsigned: {
            // tinygltf's integers are int; larger ones go out as numbers (exact below 2^53).
            const double v = json.get<double>();
            if (v >= double(INT32_MIN) && v <= double(INT32_MAX)) return tinygltf::Value(json.get<int>());
            return tinygltf::Value(v);
        }
        case nlohmann::json::value_t::number_float: return tinygltf::Value(json.get<double>());
        case nlohmann::json::value_t::string: return tinygltf::Value(json.get<std::string>());
        case nlohmann::json::value_t::array: {
            tinygltf::Value::Array array;
            array.reserve(json.size());
            for (const auto& item : json) array.push_back(to_value(item));
            return tinygltf::Value(std::move(array));
        }
        case nlohmann::json::value_t::object: {
            tinygltf::Value::Object object;
            for (const auto& [key, item] : json.items()) object.emplace(key, to_value(item));
            return tinygltf::Value(std::move(object));
        }
        default: return tinygltf::Value();
    }
}

Result<tinygltf::Model> read_glb(const std::filesystem::path& path) {
    const std::string name = quoted(path);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return make_error("glTF file " + name + " does not exist");
    tinygltf::TinyGLTF loader;
    loader.SetStoreOriginalJSONForExtrasAndExtensions(true);
    tinygltf::Model model;
    std::string error, warning;
    if (!loader.LoadBinaryFromFile(&model, &error, &warning, path.string()))
        return make_error("cannot read glTF binary " + name + ": " + (error.empty() ? "unknown tinygltf error" : error));
    if (model.buffers.empty()) return make_error("glTF binary " + name + " has no buffer");
    return model;
}

Result<nlohmann::json> extras_json(const tinygltf::Model& model, const std::filesystem::path& path) {
    if (model.extras_json_string.empty()) return nlohmann::json::object();
    auto parsed = nlohmann::json::parse(model.extras_json_string, nullptr, /*allow_exceptions=*/false);
    if (parsed.is_discarded()) return make_error("glTF binary '" + path.string() + "': extras are not valid JSON");
    return parsed;
}

Result<uint64_t> write_glb_verified(const tinygltf::Model& model, const std::filesystem::path& path,
                                    const std::function<Result<void>(const std::filesystem::path&)>& verify) {
    std::filesystem::path temporary = path;
    temporary += ".tmp";
    std::error_code ec;
    auto fail = [&](const std::string& reason) -> Error {
        std::filesystem::remove(temporary, ec);
        return make_error(reason);
    };
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) return make_error("cannot write '" + path.string() + "' (cannot create '" + temporary.string() + "')");
        tinygltf::TinyGLTF writer;
        bool written = writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/false, /*writeBinary=*/true);
        out.close();
        if (!written || !out) return fail("cannot write '" + path.string() + "' (disk full or I/O error)");
    }
    if (verify) {
        if (auto ok = verify(temporary); !ok) return fail(ok.error().reason);
    }
    const uint64_t size = std::filesystem::file_size(temporary, ec);
    if (ec) return fail("cannot write '" + path.string() + "': " + ec.message());
    std::filesystem::rename(temporary, path, ec);
    if (ec) return fail("cannot write '" + path.string() + "' (rename failed: " + ec.message() + ")");
    return size;
}

Result<std::vector<std::byte>> read_accessor_bytes(const tinygltf::Model& model, int index, ComponentType component,
                                                   ElementType element, const std::string& what) {
    const std::string label = "accessor " + std::to_string(index) + " (" + what + ")";
    if (index < 0 || size_t(index) >= model.accessors.size()) return make_error(label + " does not exist");
    const tinygltf::Accessor& accessor = model.accessors[size_t(index)];
    if (accessor.sparse.isSparse) return make_error(label + " is sparse, which HeadOn does not read");
    if (accessor.componentType != int(component) || accessor.type != int(element))
        return make_error(label + " has component type " + std::to_string(accessor.componentType) + " and type " +
                          std::to_string(accessor.type) + ", expected " + std::to_string(int(component)) + " and " +
                          std::to_string(int(element)));
    if (accessor.bufferView < 0 || size_t(accessor.bufferView) >= model.bufferViews.size())
        return make_error(label + " has no buffer view");
    const tinygltf::BufferView& view = model.bufferViews[size_t(accessor.bufferView)];
    if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size()) return make_error(label + " has no buffer");
    const std::vector<unsigned char>& data = model.buffers[size_t(view.buffer)].data;
    const size_t element_bytes = component_bytes(component) * component_count(element);
    const size_t stride = view.byteStride ? view.byteStride : element_bytes;
    if (stride < element_bytes) return make_error(label + ": byte stride " + std::to_string(stride) + " is too small");
    if (accessor.count == 0) return std::vector<std::byte>{};
    const size_t span = accessor.byteOffset + stride * (accessor.count - 1) + element_bytes;
    if (span > view.byteLength || view.byteOffset + view.byteLength > data.size())
        return make_error(label + " reaches past the end of its buffer (truncated file?)");
    std::vector<std::byte> out(accessor.count * element_bytes);
    const unsigned char* src = data.data() + view.byteOffset + accessor.byteOffset;
    if (stride == element_bytes) {
        std::memcpy(out.data(), src, out.size());
    } else {
        for (size_t i = 0; i < accessor.count; ++i) std::memcpy(&out[i * element_bytes], src + i * stride, element_bytes);
    }
    return out;
}

namespace {

// `bytes` bytes at `offset` inside buffer view `view_index`, bounds-checked.
Result<const unsigned char*> view_span(const tinygltf::Model& model, int view_index, size_t offset, size_t bytes,
                                       const std::string& label) {
    if (view_index < 0 || size_t(view_index) >= model.bufferViews.size()) return make_error(label + " has no buffer view");
    const tinygltf::BufferView& view = model.bufferViews[size_t(view_index)];
    if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size()) return make_error(label + " has no buffer");
    const std::vector<unsigned char>& data = model.buffers[size_t(view.buffer)].data;
    if (offset + bytes > view.byteLength || view.byteOffset + view.byteLength > data.size())
        return make_error(label + " reaches past the end of its buffer (truncated file?)");
    return data.data() + view.byteOffset + offset;
}

}  // namespace

Result<SparseBytes> read_sparse_accessor_bytes(const tinygltf::Model& model, int index, ComponentType component,
                                               ElementType element, const std::string& what) {
    const std::string label = "accessor " + std::to_string(index) + " (" + what + ")";
    if (index < 0 || size_t(index) >= model.accessors.size()) return make_error(label + " does not exist");
    const tinygltf::Accessor& accessor = model.accessors[size_t(index)];
    if (!accessor.sparse.isSparse) return make_error(label + " is not sparse");
    if (accessor.bufferView >= 0) return make_error(label + " is sparse over a buffer view, which HeadOn does not read");
    if (accessor.componentType != int(component) || accessor.type != int(element))
        return make_error(label + " has component type " + std::to_string(accessor.componentType) + " and type " +
                          std::to_string(accessor.type) + ", expected " + std::to_string(int(component)) + " and " +
                          std::to_string(int(element)));
    const auto& sparse = accessor.sparse;
    if (sparse.count < 0 || size_t(sparse.count) > accessor.count) return make_error(label + ": sparse count out of range");
    SparseBytes out;
    out.count = accessor.count;
    const size_t n = size_t(sparse.count);
    const ComponentType index_type = ComponentType(sparse.indices.componentType);
    if (index_type != ComponentType::u8 && index_type != ComponentType::u16 && index_type != ComponentType::u32)
        return make_error(label + ": sparse indices of component type " + std::to_string(sparse.indices.componentType));
    const size_t index_bytes = component_bytes(index_type);
    auto indices = view_span(model, sparse.indices.bufferView, size_t(sparse.indices.byteOffset), n * index_bytes, label + " indices");
    if (!indices) return indices.error();
    out.indices.resize(n);
    for (size_t i = 0; i < n; ++i) {
        uint32_t value = 0;
        if (index_type == ComponentType::u8) value = (*indices)[i];
        else if (index_type == ComponentType::u16) { uint16_t v; std::memcpy(&v, *indices + 2 * i, 2); value = v; }
        else std::memcpy(&value, *indices + 4 * i, 4);
        if (value >= accessor.count || (i > 0 && value <= out.indices[i - 1]))
            return make_error(label + ": sparse index " + std::to_string(value) + " out of range or not ascending");
        out.indices[i] = value;
    }
    const size_t element_bytes = component_bytes(component) * component_count(element);
    auto values = view_span(model, sparse.values.bufferView, size_t(sparse.values.byteOffset), n * element_bytes, label + " values");
    if (!values) return values.error();
    out.values.resize(n * element_bytes);
    if (n) std::memcpy(out.values.data(), *values, out.values.size());
    return out;
}

}  // namespace headon::io::gltf
