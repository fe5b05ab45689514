#include "compute/transfer/transfer_eval.h"

#include <algorithm>
#include <cmath>

#include "common/transfer_interface.h"
#include "compute/transfer/transfer_reference.h"
#include "engine/util/statistics.h"

namespace headon::transfer {

namespace {

// The true face at `expression`, as a transfer surface searched `radius` far.
Result<TransferSurface> true_surface(const face::FaceModel& model, const facefit::FaceFitTruth& truth,
                                     const std::vector<double>& expression, double radius) {
    TransferParams p;
    p.search_radius_m = float(radius);
    return build_transfer_surface(model, facefit::posed_model(model, truth.identity, expression, truth.model_to_proxy),
                                  std::vector<glm::vec4>(model.vertex_count(), glm::vec4(0.0f)), p);
}

std::vector<glm::vec4> as_vec4(const std::vector<glm::vec3>& v) {
    std::vector<glm::vec4> out;
    out.reserve(v.size());
    for (const glm::vec3& p : v) out.emplace_back(p, 1.0f);
    return out;
}

}  // namespace

TransferErrors evaluate_transfer(const face::FaceModel& model, const io::TriangleMesh& proxy,
                                 const TransferResult& transfer, const facefit::FaceFitTruth& truth,
                                 const TransferParams& params, const std::vector<std::string>& expressions) {
    TransferErrors e;
    const size_t n = proxy.positions.size();
    const uint32_t targets = model.expression_count;
    std::vector<double> rest_expression = truth.expression;
    rest_expression.resize(targets, 0.0);
    auto rest = true_surface(model, truth, rest_expression, params.search_radius_m);
    if (!rest) return e;
    const std::vector<glm::vec4> points = as_vec4(proxy.positions);
    const std::vector<glm::vec4> no_normals(n, glm::vec4(0.0f));
    // Normals are not checked against the truth (min cos −1): the truth is wherever the face is.
    const std::vector<reference::Correspondence> at_rest =
        reference::correspondences(*rest, points, no_normals, params.max_distance_m, -1.0);
    const std::vector<glm::dvec3> true_deltas =
        reference::deltas(model, *rest, at_rest, glm::dmat3(truth.model_to_proxy));

    // The transferred displacements, dense, and the feather weights.
    const std::vector<float>& weight = transfer.masks.at("face");
    const io::MorphTargets& m = transfer.morphs;
    std::vector<glm::vec3> moved(size_t(targets) * n, glm::vec3(0.0f));
    for (uint32_t j = 0; j < targets; ++j)
        for (size_t i = 0; i < m.vertices.size(); ++i) moved[j * n + m.vertices[i]] = m.deltas[j * m.vertices.size() + i];
    std::vector<uint32_t> evaluated, interior;
    for (uint32_t v = 0; v < n; ++v)
        if (weight[v] > 0 && (at_rest[v].status & HEADON_TRANSFER_REGION)) {
            evaluated.push_back(v);
            if (weight[v] >= 1.0f) interior.push_back(v);
        }
    e.evaluated = uint32_t(evaluated.size());
    e.interior = uint32_t(interior.size());

    double error_sum = 0, truth_sum = 0, feathered_sum = 0;
    for (uint32_t j = 0; j < targets; ++j) {
        TargetError t{model.target_names[model.identity_count + j]};
        std::vector<double> errors, lengths;
        for (uint32_t v : interior) {
            const glm::dvec3 truth_delta = true_deltas[j * n + v];
            errors.push_back(1000.0 * glm::length(glm::dvec3(moved[j * n + v]) - truth_delta));
            lengths.push_back(1000.0 * glm::length(truth_delta));
        }
        t.mean_mm = mean(errors);
        t.p95_mm = quantile(errors, 0.95);
        t.true_mean_mm = mean(lengths);
        for (size_t k = 0; k < errors.size(); ++k) error_sum += errors[k], truth_sum += lengths[k];
        std::vector<double> feathered;
        for (uint32_t v : evaluated)
            feathered.push_back(1000.0 * glm::length(glm::dvec3(moved[j * n + v]) - true_deltas[j * n + v]));
        feathered_sum += mean(feathered);
        e.delta_mean_mm += t.mean_mm / targets;
        e.delta_p95_mm += t.p95_mm / targets;
        e.targets.push_back(std::move(t));
    }
    e.delta_relative = truth_sum > 0 ? error_sum / truth_sum : 0.0;
    e.delta_feathered_mean_mm = feathered_sum / targets;

    // Coverage of the true narrow face area by morphed proxy vertices.
    {
        auto grid = facefit::build_proxy_grid(proxy.positions, params.max_distance_m);
        const std::vector<glm::dvec3> posed = facefit::posed_model(model, truth.identity, rest_expression, truth.model_to_proxy);
        uint32_t covered = 0, reached = 0, total = 0;
        for (uint32_t mv : model.region_vertices("narrow_face_area")) {
            ++total;
            if (!grid) continue;
            const glm::dvec3 p = posed[mv];
            const shader::ProxyGridInfo& g = grid->info;
            const glm::ivec3 cell(glm::floor((p - glm::dvec3(g.origin)) / double(g.origin.w)));
            double best = double(params.max_distance_m) * params.max_distance_m;
            uint32_t nearest = UINT32_MAX;
            for (int dz = -1; dz <= 1; ++dz)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const glm::ivec3 c = cell + glm::ivec3(dx, dy, dz);
                        if (c.x < 0 || c.y < 0 || c.z < 0 || c.x >= int(g.size_x) || c.y >= int(g.size_y) || c.z >= int(g.size_z))
                            continue;
                        const uint32_t flat = uint32_t((c.z * int(g.size_y) + c.y) * int(g.size_x) + c.x);
                        for (uint32_t k = grid->cell_start[flat]; k < grid->cell_start[flat + 1]; ++k) {
                            const uint32_t q = grid->cell_vertices[k];
                            const glm::dvec3 d = glm::dvec3(proxy.positions[q]) - p;
                            if (glm::dot(d, d) < best) best = glm::dot(d, d), nearest = q;
                        }
                    }
            reached += nearest != UINT32_MAX ? 1u : 0u;
            covered += (nearest != UINT32_MAX && weight[nearest] > 0) ? 1u : 0u;
        }
        e.coverage = total ? double(covered) / total : 0.0;
        e.coverage_reached = reached ? double(covered) / reached : 0.0;
    }

    // The proxy at single expressions against the true face there (searched 3 cm far: the undeformed
    // proxy lies that far from an open jaw).
    constexpr double k_deformed_radius_m = 0.03;
    std::vector<double> rest_distances;
    for (uint32_t v : evaluated) rest_distances.push_back(1000.0 * at_rest[v].distance);
    e.rest_mean_mm = mean(rest_distances);
    for (const std::string& name : expressions) {
        const int index = model.target_index(name);
        if (index < int(model.identity_count)) continue;
        const uint32_t j = uint32_t(index) - model.identity_count;
        std::vector<double> expression = rest_expression;
        expression[j] = 1.0;
        auto surface = true_surface(model, truth, expression, k_deformed_radius_m);
        if (!surface) continue;
        std::vector<double> weights = m.rest_weights;
        weights[j] = 1.0;
        const std::vector<glm::vec3> deformed = deform(proxy.positions, m, weights);
        std::vector<glm::vec4> moving_deformed, moving_rest;
        for (uint32_t v : evaluated) {
            // The true motion from the rest expression to this one: (1 − rest weight) · Δ.
            if ((1.0 - rest_expression[j]) * glm::length(true_deltas[j * n + v]) < 0.001) continue;
            moving_deformed.emplace_back(deformed[v], 1.0f);
            moving_rest.emplace_back(proxy.positions[v], 1.0f);
        }
        DeformedError d{name, uint32_t(moving_deformed.size())};
        const std::vector<glm::vec4> none(moving_deformed.size(), glm::vec4(0.0f));
        std::vector<double> a, b;
        for (const auto& c : reference::correspondences(*surface, moving_deformed, none, k_deformed_radius_m, -1.0))
            a.push_back(c.triangle == UINT32_MAX ? 1000.0 * k_deformed_radius_m : 1000.0 * c.distance);
        for (const auto& c : reference::correspondences(*surface, moving_rest, none, k_deformed_radius_m, -1.0))
            b.push_back(c.triangle == UINT32_MAX ? 1000.0 * k_deformed_radius_m : 1000.0 * c.distance);
        d.deformed_mm = mean(a);
        d.undeformed_mm = mean(b);
        e.deformed.push_back(d);
    }
    return e;
}

}  // namespace headon::transfer
