#include "engine/io/rig_glb.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

#include <glm/gtc/type_precision.hpp>

#include "engine/io/gltf_model.h"
#include "engine/util/quoted.h"

namespace headon::io {

namespace {

constexpr int k_rig_version = 1;
constexpr const char* k_extras_key = "headon_rig";

std::string mask_attribute(const std::string& name) {
    std::string attribute = "_MASK_";
    for (char c : name) attribute += char(std::toupper(static_cast<unsigned char>(c)));
    return attribute;
}

glm::vec3 rest_offset(const MorphTargets& morphs, size_t k) {
    glm::vec3 offset(0.0f);
    const size_t n = morphs.vertices.size();
    for (size_t t = 0; t < morphs.target_count(); ++t) offset += float(morphs.rest_weights[t]) * morphs.deltas[t * n + k];
    return offset;
}

}  // namespace

Result<void> validate_rig_mesh(const RigMesh& rig) {
    if (auto ok = validate_mesh(rig.proxy); !ok) return make_error("proxy: " + ok.error().reason);
    const size_t n = rig.proxy.positions.size();
    if (n == 0 || rig.proxy.triangles.empty()) return make_error("proxy: empty mesh");
    if (rig.proxy.normals.size() != n) return make_error("proxy: needs one normal per vertex");
    if (rig.skin.size() != n) return make_error("skin: " + std::to_string(rig.skin.size()) + " weights for " + std::to_string(n) + " vertices");
    for (size_t v = 0; v < n; ++v) {
        const glm::vec3 w = rig.skin[v];
        if (!(w.x >= 0 && w.y >= 0 && w.z >= 0) || std::abs(w.x + w.y + w.z - 1.0f) > 1e-3f)
            return make_error("skin: the weights of vertex " + std::to_string(v) + " are not a partition of 1");
    }
    for (const auto& [name, mask] : rig.masks) {
        if (name.empty()) return make_error("masks: a mask without a name");
        if (mask.size() != n) return make_error("masks: '" + name + "' has " + std::to_string(mask.size()) + " values for " + std::to_string(n) + " vertices");
    }
    const MorphTargets& m = rig.morphs;
    if (m.rest_weights.size() != m.names.size()) return make_error("morph targets: names and rest weights disagree in number");
    if (m.deltas.size() != m.target_count() * m.vertices.size()) return make_error("morph targets: deltas are not targets × vertices");
    for (size_t k = 0; k < m.vertices.size(); ++k)
        if (m.vertices[k] >= n || (k > 0 && m.vertices[k] <= m.vertices[k - 1]))
            return make_error("morph targets: vertex list not ascending inside the proxy");
    for (const glm::dvec3& p : rig.skeleton.rest_positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return make_error("skeleton: a joint is not finite");
    return {};
}

Result<uint64_t> write_rig_glb(const std::filesystem::path& path, const RigMesh& rig) {
    if (auto ok = validate_rig_mesh(rig); !ok) return make_error("cannot write " + quoted(path) + ": " + ok.error().reason);
    const size_t n = rig.proxy.positions.size();
    const MorphTargets& morphs = rig.morphs;
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "HeadOn";
    gltf::GlbBuilder builder(model);

    std::vector<glm::vec3> base = rig.proxy.positions;
    for (size_t k = 0; k < morphs.vertices.size(); ++k) base[morphs.vertices[k]] -= rest_offset(morphs, k);
    glm::vec3 lo = base[0], hi = base[0];
    for (const glm::vec3& p : base) lo = glm::min(lo, p), hi = glm::max(hi, p);

    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    auto add_vec3 = [&](const std::vector<glm::vec3>& values, const char* name, bool bounds) {
        const int view = builder.add_view(values, 0, gltf::ViewTarget::vertices, name);
        gltf::AccessorDesc desc{.component = gltf::ComponentType::f32, .element = gltf::ElementType::vec3, .count = values.size()};
        if (bounds) desc.min = {lo.x, lo.y, lo.z}, desc.max = {hi.x, hi.y, hi.z};
        return builder.add_accessor(view, desc);
    };
    primitive.attributes["POSITION"] = add_vec3(base, "positions", true);
    primitive.attributes["NORMAL"] = add_vec3(rig.proxy.normals, "normals", false);
    if (!rig.proxy.colors.empty()) {
        std::vector<glm::u8vec4> rgba;  // normalised u8 colours must be 4-byte elements: RGBA
        for (const glm::u8vec3& c : rig.proxy.colors) rgba.emplace_back(c, 255);
        primitive.attributes["COLOR_0"] =
            builder.add_accessor(builder.add_view(rgba, 0, gltf::ViewTarget::vertices, "colors"),
                                 {.component = gltf::ComponentType::u8, .element = gltf::ElementType::vec4, .count = n, .normalized = true});
    }
    const std::vector<glm::u8vec4> joints(n, glm::u8vec4(0, 1, 2, 0));
    std::vector<glm::vec4> weights(n);
    for (size_t v = 0; v < n; ++v) weights[v] = glm::vec4(rig.skin[v], 0.0f);
    primitive.attributes["JOINTS_0"] = builder.add_accessor(builder.add_view(joints, 0, gltf::ViewTarget::vertices, "joints"),
                                                            {.component = gltf::ComponentType::u8, .element = gltf::ElementType::vec4, .count = n});
    primitive.attributes["WEIGHTS_0"] = builder.add_accessor(builder.add_view(weights, 0, gltf::ViewTarget::vertices, "weights"),
                                                             {.component = gltf::ComponentType::f32, .element = gltf::ElementType::vec4, .count = n});
    nlohmann::json mask_index = nlohmann::json::array();
    for (const auto& [name, mask] : rig.masks) {
        const std::string attribute = mask_attribute(name);
        primitive.attributes[attribute] = builder.add_accessor(builder.add_view(mask, 0, gltf::ViewTarget::vertices, attribute),
                                                               {.component = gltf::ComponentType::f32, .element = gltf::ElementType::scalar, .count = n});
        mask_index.push_back({{"name", name}, {"attribute", attribute}});
    }
    if (!morphs.vertices.empty()) {
        const int index_view = builder.add_view(morphs.vertices, 0, gltf::ViewTarget::none, "morph_vertices");
        const size_t m = morphs.vertices.size();
        for (size_t t = 0; t < morphs.target_count(); ++t) {
            const std::vector<glm::vec3> values(morphs.deltas.begin() + std::ptrdiff_t(t * m), morphs.deltas.begin() + std::ptrdiff_t((t + 1) * m));
            glm::vec3 dlo(0.0f), dhi(0.0f);  // the base of a sparse accessor is zero
            for (const glm::vec3& d : values) dlo = glm::min(dlo, d), dhi = glm::max(dhi, d);
            tinygltf::Accessor accessor;
            accessor.bufferView = -1;
            accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
            accessor.type = TINYGLTF_TYPE_VEC3;
            accessor.count = n;
            accessor.minValues = {dlo.x, dlo.y, dlo.z};
            accessor.maxValues = {dhi.x, dhi.y, dhi.z};
            accessor.name = morphs.names[t];
            accessor.sparse.isSparse = true;
            accessor.sparse.count = int(m);
            accessor.sparse.indices.bufferView = index_view;
            accessor.sparse.indices.byteOffset = 0;
            accessor.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
            accessor.sparse.values.bufferView = builder.add_view(values, 0, gltf::ViewTarget::none, morphs.names[t]);
            accessor.sparse.values.byteOffset = 0;
            model.accessors.push_back(std::move(accessor));
            primitive.targets.push_back({{"POSITION", int(model.accessors.size() - 1)}});
        }
    }
    const int triangles = builder.add_view(rig.proxy.triangles, 0, gltf::ViewTarget::indices, "indices");
    primitive.indices = builder.add_accessor(triangles, {.component = gltf::ComponentType::u32, .element = gltf::ElementType::scalar,
                                                         .count = rig.proxy.triangles.size() * 3});
    tinygltf::Mesh mesh;
    mesh.name = "proxy";
    mesh.primitives.push_back(std::move(primitive));
    if (!morphs.vertices.empty()) {
        mesh.weights = morphs.rest_weights;
        mesh.extras = gltf::to_value({{"targetNames", morphs.names}});
    }
    model.meshes.push_back(std::move(mesh));

    // Nodes: 0 the skinned mesh, 1–3 the joints (each translated from its parent), the chain's root in the scene.
    tinygltf::Node mesh_node;
    mesh_node.name = "proxy";
    mesh_node.mesh = 0;
    mesh_node.skin = 0;
    model.nodes.push_back(mesh_node);
    std::vector<glm::mat4> inverse_bind;
    for (uint32_t j = 0; j < joint_count; ++j) {
        tinygltf::Node joint;
        joint.name = joint_names[j];
        const glm::dvec3 parent = joint_parents[j] < 0 ? glm::dvec3(0.0) : rig.skeleton.rest_positions[size_t(joint_parents[j])];
        const glm::dvec3 local = rig.skeleton.rest_positions[j] - parent;
        joint.translation = {local.x, local.y, local.z};
        if (j + 1 < joint_count) joint.children = {int(j + 2)};
        model.nodes.push_back(joint);
        glm::mat4 inverse(1.0f);
        inverse[3] = glm::vec4(-glm::vec3(rig.skeleton.rest_positions[j]), 1.0f);
        inverse_bind.push_back(inverse);
    }
    tinygltf::Skin skin;
    skin.name = "upper_body";
    skin.joints = {1, 2, 3};
    skin.skeleton = 1;
    skin.inverseBindMatrices = builder.add_accessor(builder.add_view(inverse_bind, 0, gltf::ViewTarget::none, "inverse_bind"),
                                                    {.component = gltf::ComponentType::f32, .element = gltf::ElementType::mat4, .count = joint_count});
    model.skins.push_back(skin);
    tinygltf::Scene scene;
    scene.nodes = {0, 1};
    model.scenes.push_back(scene);
    model.defaultScene = 0;
    model.extras = gltf::to_value({{k_extras_key, {{"version", k_rig_version}, {"joints", joint_names}, {"masks", mask_index},
                                                   {"morph_vertices", morphs.vertices.size()}}}});

    return gltf::write_glb_verified(model, path, [&](const std::filesystem::path& written) -> Result<void> {
        auto back = read_rig_glb(written);
        if (!back) return back.error();
        if (back->proxy.positions.size() != n || back->morphs.vertices != morphs.vertices || back->masks.size() != rig.masks.size())
            return make_error(quoted(path) + " did not read back as written");
        return {};
    });
}

Result<RigMesh> read_rig_glb(const std::filesystem::path& path) {
    auto model = gltf::read_glb(path);
    if (!model) return model.error();
    auto fail = [&](const std::string& why) { return make_error(quoted(path) + ": " + why); };
    auto extras = gltf::extras_json(*model, path);
    if (!extras) return extras.error();
    if (!extras->contains(k_extras_key)) return fail("not a HeadOn rig (no " + std::string(k_extras_key) + " extras)");
    const nlohmann::json& info = (*extras)[k_extras_key];
    if (info.value("version", 0) != k_rig_version)
        return fail("rig version " + info.value("version", nlohmann::json()).dump() + ", this build reads " + std::to_string(k_rig_version));
    if (model->meshes.size() != 1 || model->meshes[0].primitives.size() != 1 || model->skins.size() != 1 || model->nodes.size() != 1 + joint_count)
        return fail("expected one mesh with one primitive, one skin and " + std::to_string(joint_count) + " joints");
    const tinygltf::Mesh& mesh = model->meshes[0];
    const tinygltf::Primitive& primitive = mesh.primitives[0];
    auto attribute = [&](const std::string& name) { auto it = primitive.attributes.find(name); return it == primitive.attributes.end() ? -1 : it->second; };
    RigMesh rig;
    using gltf::ComponentType, gltf::ElementType;
    auto positions = gltf::read_accessor<glm::vec3>(*model, attribute("POSITION"), ComponentType::f32, ElementType::vec3, "positions");
    if (!positions) return fail(positions.error().reason);
    const size_t n = positions->size();
    rig.proxy.positions = std::move(*positions);
    auto normals = gltf::read_accessor<glm::vec3>(*model, attribute("NORMAL"), ComponentType::f32, ElementType::vec3, "normals");
    if (!normals) return fail(normals.error().reason);
    rig.proxy.normals = std::move(*normals);
    if (attribute("COLOR_0") >= 0) {
        auto colors = gltf::read_accessor<glm::u8vec4>(*model, attribute("COLOR_0"), ComponentType::u8, ElementType::vec4, "colors");
        if (!colors) return fail(colors.error().reason);
        for (const glm::u8vec4& c : *colors) rig.proxy.colors.emplace_back(c);
    }
    auto indices = gltf::read_accessor<uint32_t>(*model, primitive.indices, ComponentType::u32, ElementType::scalar, "indices");
    if (!indices) return fail(indices.error().reason);
    if (indices->size() % 3) return fail("the index count is not a multiple of 3");
    for (size_t i = 0; i + 2 < indices->size(); i += 3) rig.proxy.triangles.emplace_back((*indices)[i], (*indices)[i + 1], (*indices)[i + 2]);
    auto weights = gltf::read_accessor<glm::vec4>(*model, attribute("WEIGHTS_0"), ComponentType::f32, ElementType::vec4, "skin weights");
    if (!weights) return fail(weights.error().reason);
    auto joints = gltf::read_accessor<glm::u8vec4>(*model, attribute("JOINTS_0"), ComponentType::u8, ElementType::vec4, "skin joints");
    if (!joints) return fail(joints.error().reason);
    if (weights->size() != n || joints->size() != n) return fail("skin attributes of another vertex count");
    rig.skin.assign(n, glm::vec3(0.0f));
    for (size_t v = 0; v < n; ++v)
        for (int k = 0; k < 4; ++k) {
            const float w = (*weights)[v][k];
            if (w == 0.0f) continue;
            if ((*joints)[v][k] >= joint_count) return fail("vertex " + std::to_string(v) + " is skinned to a joint that does not exist");
            rig.skin[v][(*joints)[v][k]] += w;
        }
    for (const auto& entry : info.value("masks", nlohmann::json::array())) {
        const std::string name = entry.value("name", ""), attr = entry.value("attribute", "");
        auto mask = gltf::read_accessor<float>(*model, attribute(attr), ComponentType::f32, ElementType::scalar, "mask " + name);
        if (!mask) return fail(mask.error().reason);
        rig.masks[name] = std::move(*mask);
    }
    // The joints: translations down the chain from the root node.
    const tinygltf::Skin& skin = model->skins[0];
    if (skin.joints.size() != joint_count) return fail("the skin does not have " + std::to_string(joint_count) + " joints");
    glm::dvec3 parent(0.0);
    for (uint32_t j = 0; j < joint_count; ++j) {
        const int node = skin.joints[j];
        if (node < 0 || size_t(node) >= model->nodes.size() || model->nodes[size_t(node)].name != joint_names[j] ||
            model->nodes[size_t(node)].translation.size() != 3)
            return fail(std::string("joint '") + joint_names[j] + "' missing or without a translation");
        const auto& t = model->nodes[size_t(node)].translation;
        parent += glm::dvec3(t[0], t[1], t[2]);
        rig.skeleton.rest_positions[j] = parent;
    }
    // Morph targets: sparse over zeros, all on the same vertex list; the base had the rest expression taken out.
    if (!primitive.targets.empty()) {
        const auto names = nlohmann::json::parse(mesh.extras_json_string.empty() ? std::string("{}") : mesh.extras_json_string, nullptr, false);
        if (!names.is_object() || !names.contains("targetNames") || names["targetNames"].size() != primitive.targets.size() ||
            mesh.weights.size() != primitive.targets.size())
            return fail("morph targets without targetNames or default weights for each");
        MorphTargets& morphs = rig.morphs;
        morphs.names = names["targetNames"].get<std::vector<std::string>>();
        morphs.rest_weights = mesh.weights;
        for (size_t t = 0; t < primitive.targets.size(); ++t) {
            const auto it = primitive.targets[t].find("POSITION");
            if (it == primitive.targets[t].end()) return fail("morph target " + morphs.names[t] + " has no POSITION");
            auto sparse = gltf::read_sparse_accessor_bytes(*model, it->second, ComponentType::f32, ElementType::vec3, morphs.names[t]);
            if (!sparse) return fail(sparse.error().reason);
            if (sparse->count != n) return fail("morph target " + morphs.names[t] + " of another vertex count");
            if (t == 0) morphs.vertices = sparse->indices;
            else if (sparse->indices != morphs.vertices) return fail("morph target " + morphs.names[t] + " moves other vertices than the first");
            const size_t first = morphs.deltas.size();
            morphs.deltas.resize(first + sparse->indices.size());
            std::memcpy(morphs.deltas.data() + first, sparse->values.data(), sparse->values.size());
        }
        for (size_t k = 0; k < morphs.vertices.size(); ++k) rig.proxy.positions[morphs.vertices[k]] += rest_offset(morphs, k);
    }
    if (auto ok = validate_rig_mesh(rig); !ok) return fail(ok.error().reason);
    return rig;
}

}  // namespace headon::io
