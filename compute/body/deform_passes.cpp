#include "compute/body/deform_passes.h"

#include <algorithm>
#include <cstring>

#include "common/body_interface.h"
#include "compute/common/pass_helpers.h"

namespace headon::body {

Result<RigGpu> RigGpu::create(gpu::Context& context, const io::TriangleMesh& proxy, const io::MorphTargets& morph,
                              const io::SkinWeights& weights, const io::Skeleton& skeleton, const std::string& name) {
    const size_t n = proxy.positions.size();
    if (n == 0) return make_error("rig: the proxy has no vertices");
    if (proxy.normals.size() != n) return make_error("rig: the proxy has no vertex normals");
    if (weights.size() != n)
        return make_error("rig: " + std::to_string(weights.size()) + " skin weights for " + std::to_string(n) +
                          " proxy vertices");
    const size_t k_count = morph.vertices.size();
    if (morph.deltas.size() != morph.target_count() * k_count || morph.rest_weights.size() != morph.target_count())
        return make_error("rig: the morph targets' deltas or rest weights do not match their vertex and target counts");
    for (uint32_t v : morph.vertices)
        if (v >= n) return make_error("rig: a morph target moves vertex " + std::to_string(v) + ", beyond the proxy");

    RigGpu out;
    out.m_name = name;
    out.m_skeleton = skeleton;
    out.m_morph.names = morph.names;
    out.m_morph.rest_weights = morph.rest_weights;
    out.m_vertex_count = uint32_t(n);
    out.m_sparse_count = uint32_t(k_count);
    out.m_target_count = uint32_t(morph.target_count());
    // Unmoved vertices point at the zero displacement after the sparse ones (morph.comp).
    std::vector<uint32_t> slot(n, uint32_t(k_count));
    for (size_t k = 0; k < k_count; ++k) slot[morph.vertices[k]] = uint32_t(k);
    for (size_t v = 0; v < n; ++v) {
        out.m_rest_data.emplace_back(proxy.positions[v], 1.0f);
        out.m_normal_data.emplace_back(proxy.normals[v], 0.0f);
        float slot_bits;
        std::memcpy(&slot_bits, &slot[v], sizeof(slot_bits));
        out.m_weight_data.emplace_back(weights[v], slot_bits);
    }
    for (const glm::vec3& d : morph.deltas) out.m_delta_data.emplace_back(d, 0.0f);
    // morph.comp reads targets four at a time: zero targets up to a multiple of 4.
    out.m_delta_data.resize(((morph.target_count() + 3) / 4) * 4 * k_count, glm::vec4(0.0f));
    if (out.m_delta_data.empty()) out.m_delta_data.emplace_back(0.0f);  // a buffer must not be empty

    auto make = [&](gpu::Buffer& buffer, size_t bytes, const char* what) -> Result<void> {
        auto created = gpu::Buffer::create(context, {.size = bytes, .name = name + "." + what});
        if (!created) return created.error();
        buffer = std::move(*created);
        return {};
    };
    const size_t v4 = sizeof(glm::vec4);
    if (auto ok = make(out.m_rest, n * v4, "rest"); !ok) return ok.error();
    if (auto ok = make(out.m_normals, n * v4, "normals"); !ok) return ok.error();
    if (auto ok = make(out.m_weights, n * v4, "weights"); !ok) return ok.error();
    if (auto ok = make(out.m_deltas, out.m_delta_data.size() * v4, "deltas"); !ok) return ok.error();
    return out;
}

DeformedBuffers RigGpu::add_deformation(graph::FrameGraph& graph, const RigPose& pose) {
    graph::BufferHandle rest = graph.import_buffer(m_name + ".rest", m_rest);
    graph::BufferHandle normals = graph.import_buffer(m_name + ".normals", m_normals);
    graph::BufferHandle weights = graph.import_buffer(m_name + ".weights", m_weights);
    graph::BufferHandle deltas = graph.import_buffer(m_name + ".deltas", m_deltas);
    if (!m_uploaded) {
        const size_t v4 = sizeof(glm::vec4);
        rest = graph.add_upload(m_name + ".rest.upload", rest, m_rest_data.data(), m_rest_data.size() * v4);
        normals = graph.add_upload(m_name + ".normals.upload", normals, m_normal_data.data(), m_normal_data.size() * v4);
        weights = graph.add_upload(m_name + ".weights.upload", weights, m_weight_data.data(), m_weight_data.size() * v4);
        deltas = graph.add_upload(m_name + ".deltas.upload", deltas, m_delta_data.data(), m_delta_data.size() * v4);
        m_uploaded = true;
    }

    // This frame's parameters.
    shader::BodyPose gpu_pose{};
    gpu_pose.root = glm::mat4(pose.root);
    for (uint32_t j = 0; j < io::joint_count; ++j) {
        gpu_pose.rotations[j] = glm::vec4(glm::vec3(pose.rotations[j]), 0.0f);
        gpu_pose.joints[j] = glm::vec4(glm::vec3(m_skeleton.rest_positions[j]), 0.0f);
    }
    std::vector<float> coefficients;
    for (double c : reference::morph_coefficients(m_morph, pose)) coefficients.push_back(float(c));
    coefficients.resize(std::max<size_t>(4, (coefficients.size() + 3) / 4 * 4), 0.0f);  // vec4s for morph.comp
    graph::BufferHandle pose_buffer = graph.upload_new_buffer(m_name + ".pose", &gpu_pose, sizeof(gpu_pose));
    graph::BufferHandle coefficient_buffer =
        graph.upload_new_buffer(m_name + ".coefficients", coefficients.data(), coefficients.size() * sizeof(float));

    const shader::BodyMorphPush morph_push{m_sparse_count, m_target_count, 0, 0};
    const gpu::ComputePipeline* morph_pipeline =
        graph.compute_pipeline(passes::storage_buffers_pipeline("body/morph", 3, sizeof(morph_push)));
    struct MorphData {
        graph::BufferHandle deltas, coefficients, offsets;
    };
    const graph::BufferHandle offsets = graph.add_pass<MorphData>(
        "body.morph", graph::PassKind::compute,
        [&](graph::PassBuilder& b, MorphData& d) {
            d.deltas = b.read(deltas);
            d.coefficients = b.read(coefficient_buffer);
            d.offsets = b.write(b.create_buffer({.size = (m_sparse_count + 1ull) * sizeof(glm::vec4), .name = m_name + ".offsets"}));
        },
        [morph_pipeline, morph_push](const MorphData& d, graph::PassContext& ctx) {
            ctx.dispatch(morph_pipeline, {d.deltas, d.coefficients, d.offsets}, morph_push,
                         {(morph_push.sparse_count + 1 + HEADON_BODY_WORKGROUP - 1) / HEADON_BODY_WORKGROUP, 1, 1});
        }).offsets;

    const shader::BodySkinPush skin_push{m_vertex_count, 0, 0, 0};
    const gpu::ComputePipeline* skin_pipeline =
        graph.compute_pipeline(passes::storage_buffers_pipeline("body/skin", 7, sizeof(skin_push)));
    struct SkinData {
        graph::BufferHandle rest, normals, weights, offsets, pose, positions_out, normals_out;
    };
    const SkinData& skinned = graph.add_pass<SkinData>(
        "body.skin", graph::PassKind::compute,
        [&](graph::PassBuilder& b, SkinData& d) {
            d.rest = b.read(rest);
            d.normals = b.read(normals);
            d.weights = b.read(weights);
            d.offsets = b.read(offsets);
            d.pose = b.read(pose_buffer);
            const VkDeviceSize bytes = VkDeviceSize(m_vertex_count) * sizeof(glm::vec4);
            d.positions_out = b.write(b.create_buffer({.size = bytes, .name = m_name + ".deformed.positions"}));
            d.normals_out = b.write(b.create_buffer({.size = bytes, .name = m_name + ".deformed.normals"}));
        },
        [skin_pipeline, skin_push](const SkinData& d, graph::PassContext& ctx) {
            ctx.dispatch(skin_pipeline, {d.rest, d.normals, d.weights, d.offsets, d.pose, d.positions_out, d.normals_out},
                         skin_push, {(skin_push.vertex_count + HEADON_BODY_WORKGROUP - 1) / HEADON_BODY_WORKGROUP, 1, 1});
        });
    return {skinned.positions_out, skinned.normals_out, rest, weights};
}

}  // namespace headon::body
