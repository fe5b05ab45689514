#include "compute/transfer/transfer_conformance.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/common/gpu_run.h"
#include "compute/face/blendshape_passes.h"
#include "compute/face/blendshape_reference.h"
#include "compute/face/face_conformance.h"
#include "compute/facefit/face_fit.h"
#include "compute/transfer/model_masks.h"
#include "compute/transfer/transfer_passes.h"
#include "compute/transfer/transfer_reference.h"

namespace headon::transfer {

namespace {

using conformance::Check;
using conformance::ErrorStats;

// Tolerances (docs/accuracy.md states the measured errors beside them):
// - correspondences: the GPU computes in float on coordinates of ~0.8 m (rounding ~1e-7 m per
//   operation) what the reference computes in double from the same float inputs; triangles whose
//   points lie within HEADON_TRANSFER_TIE_M (1 µm) of each other count as one, so rounding can pick
//   a point up to that much farther on one side: 2 µm;
// - masks: three float products of values ≤ 1: 1e-5;
// - deltas: snorm16 × scale (≤ ~3 cm) summed over three corners and rotated, in float: 1e-7 m.
constexpr double k_correspondence_tol_m = 2e-6;
constexpr double k_mask_tol = 1e-5;
constexpr double k_delta_tol_m = 1e-7;

reference::Correspondence to_double(const shader::TransferCorrespondence& c) {
    return {glm::dvec3(c.barycentric), double(c.barycentric.w), c.triangle, c.status, glm::dvec4(0.0)};
}

}  // namespace

std::vector<Check> check_transfer_kernels(gpu::Context& context, graph::TransientPool& pool,
                                          const face::FaceModel& model, uint32_t seed) {
    const std::string suffix = ".seed" + std::to_string(seed);
    std::vector<Check> checks;
    auto failed = [&](const std::string& reason) {
        checks.push_back({"transfer" + suffix, INFINITY, INFINITY, 0, false, "", reason});
        return checks;
    };
    auto gpu_model = face::FaceModelGpu::create(context, model);
    if (!gpu_model) return failed("model upload failed: " + gpu_model.error().reason);

    // The fit and the "proxy": two identities of the same model, posed alike.
    std::vector<double> fitted = face::random_coefficients(model, seed);
    for (uint32_t j = model.identity_count; j < model.target_count(); ++j) fitted[j] *= 0.3;
    std::vector<double> other = fitted;
    const std::vector<double> shift = face::random_coefficients(model, seed + 1000);
    for (uint32_t i = 0; i < model.identity_count; ++i) other[i] += 0.5 * shift[i];
    const glm::dmat4 pose = glm::translate(glm::dmat4(1.0), glm::dvec3(0.02, -0.04, 0.8)) *
                            glm::rotate(glm::dmat4(1.0), glm::radians(12.0), glm::normalize(glm::dvec3(0.3, 1, 0.1)));
    auto posed = [&](const std::vector<double>& c) {
        std::vector<glm::dvec3> v = face::reference::evaluate(model, c);
        for (glm::dvec3& p : v) p = glm::dvec3(pose * glm::dvec4(p, 1.0));
        return v;
    };
    const std::vector<glm::dvec3> surface_positions = posed(fitted);
    const std::vector<glm::dvec3> proxy_positions = posed(other);
    const std::vector<glm::dvec3> proxy_normals = face::reference::vertex_normals(model, proxy_positions);
    std::vector<glm::vec4> points, normals;
    for (const char* region : {"face", "head_and_neck"})
        for (uint32_t v : model.region_vertices(region)) {
            points.emplace_back(glm::vec3(proxy_positions[v]), 1.0f);
            normals.emplace_back(glm::vec3(glm::normalize(proxy_normals[v])), 0.0f);
        }
    TransferParams params;
    const std::vector<double> identity(fitted.begin(), fitted.begin() + model.identity_count);
    auto masks = model_region_masks(model, facefit::posed_model(model, identity, {}, glm::dmat4(1.0)), params);
    if (!masks) return failed(masks.error().reason);
    auto surface = build_transfer_surface(model, surface_positions, std::move(*masks), params);
    if (!surface) return failed(surface.error().reason);

    const uint32_t n = uint32_t(points.size());
    const shader::TransferCorrespondencePush push = correspondence_push(n, params);
    std::vector<shader::TransferCorrespondence> gpu_correspondences;
    std::vector<glm::vec4> gpu_masks, gpu_deltas;
    auto run = gpu_run::run_once(context, pool, [&](graph::FrameGraph& g) {
        const face::FaceModelBuffers model_buffers = gpu_model->import(g);
        const TransferSurfaceBuffers surface_buffers = upload_transfer_surface(g, *surface);
        const CorrespondenceBuffers c = add_correspondences(g, surface_buffers, upload_proxy(g, points, normals), push);
        const graph::BufferHandle d =
            add_transferred_deltas(g, model_buffers, surface_buffers, c.correspondences, delta_push(model, n, pose));
        gpu_run::read_into(g, "readback.transfer.correspondences", c.correspondences, gpu_correspondences);
        gpu_run::read_into(g, "readback.transfer.masks", c.masks, gpu_masks);
        gpu_run::read_into(g, "readback.transfer.deltas", d, gpu_deltas);
    });
    if (!run) return failed("GPU run failed: " + run.error().reason);
    if (gpu_correspondences.size() != n || gpu_masks.size() != n || gpu_deltas.size() != size_t(n) * model.expression_count)
        return failed("readback size mismatch");

    const std::vector<reference::Correspondence> cpu =
        reference::correspondences(*surface, points, normals, push.max_distance_m, push.min_normal_cos);
    ErrorStats correspondence, mask;
    size_t kept = 0, region = 0, disagreements = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const reference::Correspondence g = to_double(gpu_correspondences[i]);
        const reference::Correspondence& c = cpu[i];
        if (g.status != c.status) {
            // A threshold (distance, normal angle) met on one side only, or a nearest-vertex near-tie.
            ++disagreements;
            correspondence.add(INFINITY);
            continue;
        }
        if (!(c.status & HEADON_TRANSFER_FOUND)) continue;
        kept += (c.status & HEADON_TRANSFER_KEPT) ? 1 : 0;
        region += (c.status & HEADON_TRANSFER_REGION) ? 1 : 0;
        correspondence.add(g.distance - c.distance);
        if (g.triangle == c.triangle) {
            glm::dvec3 pg(0.0), pc(0.0);
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3 corner(surface->positions[surface->triangles[c.triangle][k]]);
                pg += g.barycentric[k] * corner;
                pc += c.barycentric[k] * corner;
            }
            correspondence.add(glm::length(pg - pc));
        }
        for (int k = 0; k < 4; ++k) mask.add(double(gpu_masks[i][k]) - c.mask[k]);
    }
    checks.push_back(correspondence.check("transfer.correspondences" + suffix, k_correspondence_tol_m, "m",
                                          std::to_string(kept) + " of " + std::to_string(n) + " kept, " +
                                              std::to_string(region) + " in the face region, " +
                                              std::to_string(disagreements) + " status disagreements"));
    checks.push_back(mask.check("transfer.masks" + suffix, k_mask_tol, "mask", std::to_string(n) + " proxy vertices"));

    // Deltas, from the GPU's correspondences.
    std::vector<reference::Correspondence> fed;
    for (const auto& c : gpu_correspondences) fed.push_back(to_double(c));
    const std::vector<glm::dvec3> cpu_deltas = reference::deltas(model, *surface, fed, glm::dmat3(glm::dmat3(glm::mat3(pose))));
    ErrorStats delta;
    double largest = 0;
    for (size_t k = 0; k < cpu_deltas.size(); ++k) {
        delta.add(glm::length(glm::dvec3(gpu_deltas[k]) - cpu_deltas[k]));
        largest = std::max(largest, glm::length(cpu_deltas[k]));
    }
    checks.push_back(delta.check("transfer.deltas" + suffix, k_delta_tol_m, "m",
                                 std::to_string(model.expression_count) + " targets × " + std::to_string(n) +
                                     " vertices, largest " + std::to_string(largest * 1000.0) + " mm"));
    return checks;
}

}  // namespace headon::transfer
