#include "compute/facefit/facefit_reference.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>

#include "compute/icp/icp_reference.h"

namespace headon::facefit::reference {

namespace {

constexpr uint32_t k_residual = HEADON_FIT_RESIDUAL_COLUMN;

uint32_t column_of(uint32_t u) { return u < 6 ? u : u + 2; }

double target_weight(uint32_t t, const LmRule& rule) {
    if (t < rule.identity_count) return rule.identity_weight;
    if (t < rule.identity_count + rule.expression_count) return rule.expression_weight;
    return 0.0;
}

// Unknown u ≥ 6 is target layout.first_target() + u − 6, as in glsl/facefit/solve_body.glsl.
double regulariser(uint32_t u, const LmRule& rule) {
    return u < 6 ? 0.0 : target_weight(rule.layout.first_target() + u - 6, rule);
}

bool unused(uint32_t u, const LmRule& rule) {
    if (u < 6) return false;
    const uint32_t t = rule.layout.first_target() + u - 6;
    return t >= rule.identity_count + rule.expression_count || t < rule.frozen_targets;
}

}  // namespace

std::vector<Constraint> closest_points(const glm::dmat4& pose, std::span<const glm::dvec3> positions,
                                       std::span<const glm::dvec3> normals,
                                       std::span<const uint32_t> constraint_vertices, uint32_t dense_count,
                                       std::span<const Constraint> landmarks, std::span<const glm::dvec3> proxy_points,
                                       std::span<const glm::dvec3> proxy_normals, const ClosestPointRule& rule) {
    std::vector<Constraint> out;
    out.reserve(dense_count + landmarks.size());
    const glm::dmat3 R(pose);
    for (uint32_t i = 0; i < dense_count; ++i) {
        const uint32_t v = constraint_vertices[i];
        const glm::dvec3 p = glm::dvec3(pose * glm::dvec4(positions[v], 1.0));
        const glm::dvec3 n = glm::normalize(R * normals[v]);
        double best = rule.max_distance_m * rule.max_distance_m;
        size_t best_vertex = std::numeric_limits<size_t>::max();
        for (size_t q = 0; q < proxy_points.size(); ++q) {
            const glm::dvec3 d = proxy_points[q] - p;
            const double d2 = glm::dot(d, d);
            if (d2 < best || (d2 == best && q < best_vertex)) {
                best = d2;
                best_vertex = q;
            }
        }
        Constraint c{.target = p, .normal = n};
        if (best_vertex != std::numeric_limits<size_t>::max() &&
            glm::dot(proxy_normals[best_vertex], n) >= rule.min_normal_cos) {
            const double s = rule.robust_scale_m;
            const double robust = s > 0 ? 1.0 / (1.0 + best / (s * s)) : 1.0;
            c = {proxy_points[best_vertex], rule.point_weight * robust, proxy_normals[best_vertex],
                 rule.plane_weight * robust};
        }
        out.push_back(c);
    }
    out.insert(out.end(), landmarks.begin(), landmarks.end());
    return out;
}

std::vector<double> jacobian_rows(const face::FaceModel& model, const glm::dmat4& pose,
                                  std::span<const glm::dvec3> positions, std::span<const uint32_t> constraint_vertices,
                                  std::span<const Constraint> constraints, const FitLayout& layout) {
    const uint32_t columns = layout.columns();
    std::vector<double> rows(constraints.size() * HEADON_FIT_ROWS_PER_CONSTRAINT * columns, 0.0);
    const glm::dmat3 R(pose);
    const glm::dvec3 t(pose[3]);
    for (size_t i = 0; i < constraints.size(); ++i) {
        const uint32_t v = constraint_vertices[i];
        const glm::dvec3 rm = R * positions[v];
        const Constraint& c = constraints[i];
        const double a = std::sqrt(c.point_weight);
        const double b = std::sqrt(c.point_weight + c.plane_weight) - a;
        const glm::dvec3 e = rm + t - c.target;
        for (int k = 0; k < HEADON_FIT_ROWS_PER_CONSTRAINT; ++k) {
            glm::dvec3 w = b * c.normal[k] * c.normal;
            w[k] += a;
            const glm::dvec3 u = glm::transpose(R) * w;
            double* row = &rows[(i * HEADON_FIT_ROWS_PER_CONSTRAINT + size_t(k)) * columns];
            const glm::dvec3 rotation = glm::cross(rm, w);
            for (int j = 0; j < 3; ++j) {
                row[j] = rotation[j];
                row[3 + j] = w[j];
            }
            row[k_residual] = glm::dot(w, e);
            for (uint32_t slot = 0; slot < layout.unknowns() - 6; ++slot) {
                const uint32_t target = layout.first_target() + slot;
                if (target < model.target_count())
                    row[HEADON_FIT_FIRST_TARGET_COLUMN + slot] = glm::dot(u, model.delta(target, v));
            }
        }
    }
    return rows;
}

std::vector<double> normal_equations(std::span<const double> rows, uint32_t columns) {
    std::vector<double> gram(size_t(columns) * columns, 0.0);
    for (size_t r = 0; r + columns <= rows.size(); r += columns) {
        const double* row = &rows[r];
        for (uint32_t i = 0; i < columns; ++i) {
            if (row[i] == 0.0) continue;
            for (uint32_t j = 0; j < columns; ++j) gram[size_t(i) * columns + j] += row[i] * row[j];
        }
    }
    return gram;
}

double candidate_energy(std::span<const double> gram, std::span<const double> coefficients, const LmRule& rule) {
    const uint32_t columns = rule.layout.columns();
    double energy = gram[size_t(k_residual) * columns + k_residual];
    for (uint32_t t = 0; t < rule.identity_count + rule.expression_count; ++t)
        energy += target_weight(t, rule) * coefficients[t] * coefficients[t];
    return energy;
}

void lm_step(LmState& state, std::span<const double> gram, const LmRule& rule) {
    const double energy = candidate_energy(gram, state.candidate_coefficients, rule);
    state.candidate_energy = energy;
    state.iterations += 1;
    const bool accept = rule.first_iteration || energy < state.accepted_energy;
    if (rule.first_iteration) {
        state.lambda = rule.lambda_initial;
    } else if (accept) {
        state.lambda = std::max(state.lambda * 0.5, 1e-6);
        state.accepted_steps += 1;
    } else {
        state.lambda = std::min(state.lambda * 4.0, 1e8);
        state.rejected_steps += 1;
    }
    if (accept) {
        state.accepted_energy = energy;
        state.accepted_pose = state.candidate_pose;
        state.accepted_gram.assign(gram.begin(), gram.end());
        state.accepted = state.candidate_coefficients;
    }
    if (rule.last_iteration) {
        state.candidate_pose = state.accepted_pose;
        state.candidate_coefficients = state.accepted;
        return;
    }
    const std::vector<double>& G = state.accepted_gram;
    const uint32_t columns = rule.layout.columns(), unknowns = rule.layout.unknowns(), first = rule.layout.first_target();
    auto g = [&](uint32_t r, uint32_t c) { return G[size_t(r) * columns + c]; };
    auto diagonal = [&](uint32_t u) { return g(column_of(u), column_of(u)) + regulariser(u, rule); };

    const int n = int(unknowns);
    cv::Mat S(n, n, CV_64F), rhs(n, 1, CV_64F);
    for (uint32_t u = 0; u < unknowns; ++u) {
        for (uint32_t v = 0; v < unknowns; ++v) {
            double value;
            if (unused(u, rule) || unused(v, rule))
                value = u == v ? 1.0 : 0.0;
            else if (u == v)
                value = 1.0 + state.lambda;
            else
                value = g(column_of(u), column_of(v)) /
                        std::sqrt(std::max(diagonal(u), 1e-30) * std::max(diagonal(v), 1e-30));
            S.at<double>(int(u), int(v)) = value;
        }
        double r = 0.0;
        if (!unused(u, rule)) {
            const double c = u < 6 ? 0.0 : state.accepted[first + u - 6];
            r = -(g(column_of(u), k_residual) + regulariser(u, rule) * c) / std::sqrt(std::max(diagonal(u), 1e-30));
        }
        rhs.at<double>(int(u)) = r;
    }
    cv::Mat y;
    if (!cv::solve(S, rhs, y, cv::DECOMP_CHOLESKY)) {
        state.failed_solves += 1;
        state.lambda = std::min(state.lambda * 4.0, 1e8);
        state.candidate_pose = state.accepted_pose;
        state.candidate_coefficients = state.accepted;
        return;
    }
    auto x = [&](uint32_t u) { return y.at<double>(int(u)) / std::sqrt(std::max(diagonal(u), 1e-30)); };
    // exp(ω) as ICP's reference computes it; here it turns the rotation only (about the model's origin).
    const glm::dmat3 R = glm::dmat3(icp::reference::apply_increment(glm::dmat4(1.0), {x(0), x(1), x(2), 0, 0, 0})) *
                         glm::dmat3(state.accepted_pose);
    glm::dmat4 pose(R);
    pose[3] = glm::dvec4(glm::dvec3(state.accepted_pose[3]) + glm::dvec3(x(3), x(4), x(5)), 1.0);
    state.candidate_pose = pose;
    // Targets outside the rows' window or frozen keep their accepted values.
    state.candidate_coefficients.assign(HEADON_FACE_MAX_TARGETS, 0.0);
    for (uint32_t t = 0; t < rule.identity_count + rule.expression_count; ++t) {
        double value = state.accepted[t];
        const uint32_t u = 6 + t - first;
        if (t >= first && u < unknowns && !unused(u, rule)) {
            value += x(u);
            if (t >= rule.identity_count) value = std::clamp(value, 0.0, 1.0);
        }
        state.candidate_coefficients[t] = value;
    }
}

}  // namespace headon::facefit::reference
