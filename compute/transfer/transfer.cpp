#include "compute/transfer/transfer.h"

#include <algorithm>
#include <cmath>

#include "compute/common/gpu_run.h"
#include "compute/transfer/feathering.h"
#include "compute/transfer/model_masks.h"
#include "compute/transfer/transfer_passes.h"
#include "compute/transfer/transfer_surface.h"

namespace headon::transfer {

Result<TransferResult> transfer_blendshapes(gpu::Context& context, const face::FaceModel& model,
                                            face::FaceModelGpu& model_gpu, const io::TriangleMesh& proxy,
                                            const facefit::FaceFitResult& fit, const TransferParams& params) {
    const uint32_t n = uint32_t(proxy.positions.size());
    if (n == 0 || proxy.normals.size() != proxy.positions.size())
        return make_error("transfer: the proxy mesh needs vertices with normals");
    if (fit.identity.size() != model.identity_count || fit.expression.size() != model.expression_count)
        return make_error("transfer: the fit has " + std::to_string(fit.identity.size()) + " identity and " +
                          std::to_string(fit.expression.size()) + " expression coefficients, the face model " +
                          std::to_string(model.identity_count) + " and " + std::to_string(model.expression_count));

    // The model at the fit: posed for the search, neutral (model space) for the region masks.
    const std::vector<glm::dvec3> posed =
        facefit::posed_model(model, fit.identity, fit.expression, fit.model_to_proxy);
    auto vertex_masks = model_region_masks(model, facefit::posed_model(model, fit.identity, {}, glm::dmat4(1.0)), params);
    if (!vertex_masks) return vertex_masks.error();
    auto surface = build_transfer_surface(model, posed, std::move(*vertex_masks), params);
    if (!surface) return surface.error();

    std::vector<glm::vec4> points, normals;
    points.reserve(n);
    normals.reserve(n);
    for (uint32_t v = 0; v < n; ++v) {
        points.emplace_back(proxy.positions[v], 1.0f);
        const float len = glm::length(proxy.normals[v]);
        normals.emplace_back(len > 0 ? proxy.normals[v] / len : glm::vec3(0.0f), 0.0f);
    }

    std::vector<shader::TransferCorrespondence> correspondences;
    std::vector<glm::vec4> carried_masks, deltas;
    graph::TransientPool pool(context);
    graph::FrameGraph graph(&context, &pool);
    const face::FaceModelBuffers model_buffers = model_gpu.import(graph);
    const TransferSurfaceBuffers surface_buffers = upload_transfer_surface(graph, *surface);
    const ProxyBuffers proxy_buffers = upload_proxy(graph, points, normals);
    const CorrespondenceBuffers matched =
        add_correspondences(graph, surface_buffers, proxy_buffers, correspondence_push(n, params));
    const graph::BufferHandle delta_buffer = add_transferred_deltas(graph, model_buffers, surface_buffers,
                                                                    matched.correspondences, delta_push(model, n, fit.model_to_proxy));
    gpu_run::read_into(graph, "readback.transfer.correspondences", matched.correspondences, correspondences);
    gpu_run::read_into(graph, "readback.transfer.masks", matched.masks, carried_masks);
    gpu_run::read_into(graph, "readback.transfer.deltas", delta_buffer, deltas);
    if (auto ok = graph.compile(); !ok) return ok.error();
    if (auto ok = graph.execute(); !ok) return ok.error();
    if (correspondences.size() != n || carried_masks.size() != n || deltas.size() != size_t(n) * model.expression_count)
        return make_error("transfer: readback size mismatch");

    TransferResult result;
    result.proxy_vertices = n;
    result.gpu_ms = graph.profile().total_ms();
    for (const char* prefix : {"transfer.correspondences", "transfer.deltas"})
        result.pass_ms.emplace_back(prefix, graph.profile().stage_ms(prefix));
    std::vector<bool> inside(n, false);
    for (uint32_t v = 0; v < n; ++v) {
        result.kept += (correspondences[v].status & HEADON_TRANSFER_KEPT) ? 1u : 0u;
        inside[v] = (correspondences[v].status & HEADON_TRANSFER_REGION) != 0;
        result.region += inside[v] ? 1u : 0u;
    }
    if (result.region < params.min_region_vertices)
        return make_error("transfer: only " + std::to_string(result.region) + " proxy vertices lie within " +
                          std::to_string(params.max_distance_m * 1000.0f) + " mm of the fitted face (at least " +
                          std::to_string(params.min_region_vertices) +
                          " are needed): the fit does not lie on this proxy — was it fitted to another one?");

    // Feathering: the weight rises from the region's border inward, along the proxy's edges.
    const MeshAdjacency adjacency = build_adjacency(proxy.triangles, n);
    const std::vector<double> depth = distance_to_border(adjacency, proxy.positions, inside);
    std::vector<float> weight(n, 0.0f);
    for (uint32_t v = 0; v < n; ++v)
        if (inside[v]) {
            weight[v] = feather_weight(depth[v], params.feather_m);
            result.feathered += weight[v] < 1.0f ? 1u : 0u;
        }

    io::MorphTargets& morphs = result.morphs;
    for (uint32_t j = 0; j < model.expression_count; ++j) morphs.names.push_back(model.target_names[model.identity_count + j]);
    morphs.rest_weights = fit.expression;
    for (uint32_t v = 0; v < n; ++v) {
        if (!(weight[v] > 0)) continue;
        float largest = 0;
        for (uint32_t j = 0; j < model.expression_count; ++j)
            largest = std::max(largest, glm::length(glm::vec3(deltas[size_t(j) * n + v])));
        if (largest > 0) morphs.vertices.push_back(v);  // a vertex no expression moves is left out
    }
    const size_t k = morphs.vertices.size();
    morphs.deltas.resize(size_t(model.expression_count) * k);
    for (uint32_t j = 0; j < model.expression_count; ++j)
        for (size_t i = 0; i < k; ++i) {
            const uint32_t v = morphs.vertices[i];
            morphs.deltas[j * k + i] = weight[v] * glm::vec3(deltas[size_t(j) * n + v]);
        }

    result.masks["face"] = weight;
    const std::pair<const char*, int> channels[] = {
        {"eye_left", MaskChannel::eye_left}, {"eye_right", MaskChannel::eye_right}, {"mouth_interior", MaskChannel::mouth_interior}};
    for (const auto& [name, channel] : channels) {
        std::vector<float> mask(n);
        for (uint32_t v = 0; v < n; ++v) mask[v] = std::clamp(carried_masks[v][channel], 0.0f, 1.0f);
        smooth_one_ring(adjacency, mask, params.mask_smoothing_rounds);
        result.masks[name] = std::move(mask);
    }
    return result;
}

std::vector<glm::vec3> deform(std::span<const glm::vec3> rest, const io::MorphTargets& morphs,
                              std::span<const double> weights) {
    std::vector<glm::vec3> out(rest.begin(), rest.end());
    const size_t k = morphs.vertices.size();
    for (size_t t = 0; t < morphs.target_count() && t < weights.size(); ++t) {
        const float w = float(weights[t] - morphs.rest_weights[t]);
        if (w == 0.0f) continue;
        for (size_t i = 0; i < k; ++i) out[morphs.vertices[i]] += w * morphs.deltas[t * k + i];
    }
    return out;
}

}  // namespace headon::transfer
