#include "compute/transfer/transfer_reference.h"

#include <cmath>

#include "common/transfer_interface.h"

namespace headon::transfer::reference {

namespace {

glm::dvec3 corner(const TransferSurface& s, uint32_t triangle, int k) {
    return glm::dvec3(s.positions[s.triangles[triangle][k]]);
}

glm::dvec3 point_of(const TransferSurface& s, uint32_t triangle, const glm::dvec3& w) {
    return w.x * corner(s, triangle, 0) + w.y * corner(s, triangle, 1) + w.z * corner(s, triangle, 2);
}

}  // namespace

glm::dvec3 closest_barycentric(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double v = d1 / (d1 - d3);
        return {1 - v, v, 0};
    }
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double w = d2 / (d2 - d6);
        return {1 - w, 0, w};
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return {0, 1 - w, w};
    }
    const double sum = va + vb + vc;
    if (!(sum > 0)) return {1, 0, 0};
    const double v = vb / sum, w = vc / sum;
    return {1 - v - w, v, w};
}

std::vector<Correspondence> correspondences(const TransferSurface& s, std::span<const glm::vec4> proxy_points,
                                            std::span<const glm::vec4> proxy_normals, double max_distance_m,
                                            double min_normal_cos) {
    const shader::ProxyGridInfo& g = s.grid.info;
    const double h = g.origin.w;
    const glm::dvec3 origin(g.origin);
    const glm::ivec3 size(int(g.size_x), int(g.size_y), int(g.size_z));
    std::vector<Correspondence> out(proxy_points.size());
    for (size_t i = 0; i < proxy_points.size(); ++i) {
        const glm::dvec3 p(proxy_points[i]);
        const glm::ivec3 cell(glm::floor((p - origin) / h));
        double best = h * h;
        uint32_t nearest = UINT32_MAX;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const glm::ivec3 c = cell + glm::ivec3(dx, dy, dz);
                    if (glm::any(glm::lessThan(c, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(c, size))) continue;
                    const uint32_t flat = uint32_t((c.z * size.y + c.y) * size.x + c.x);
                    for (uint32_t k = s.grid.cell_start[flat]; k < s.grid.cell_start[flat + 1]; ++k) {
                        const uint32_t q = s.grid.cell_vertices[k];
                        const glm::dvec3 d = glm::dvec3(s.points[q]) - p;
                        const double d2 = glm::dot(d, d);
                        if (d2 < best || (d2 == best && q < nearest)) best = d2, nearest = q;
                    }
                }
        Correspondence& r = out[i];
        if (nearest == UINT32_MAX) continue;
        double best_point = INFINITY;
        const glm::uvec2 fan = s.fan_ranges[nearest];
        for (uint32_t k = fan.x; k < fan.x + fan.y; ++k) {
            const uint32_t t = s.fan_triangles[k];
            const glm::dvec3 w = closest_barycentric(p, corner(s, t, 0), corner(s, t, 1), corner(s, t, 2));
            const double d = glm::length(point_of(s, t, w) - p);
            if (d < best_point - HEADON_TRANSFER_TIE_M) best_point = d, r.triangle = t, r.barycentric = w, r.distance = d;
        }
        if (r.triangle == UINT32_MAX) continue;
        r.status = HEADON_TRANSFER_FOUND;
        const glm::dvec3 a = corner(s, r.triangle, 0), b = corner(s, r.triangle, 1), c = corner(s, r.triangle, 2);
        const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
        if (r.distance <= max_distance_m && glm::dot(n, glm::dvec3(proxy_normals[i])) >= min_normal_cos) {
            r.status |= HEADON_TRANSFER_KEPT;
            const glm::uvec4 tri = s.triangles[r.triangle];
            if (tri.w & HEADON_TRANSFER_TRIANGLE_IN_REGION) r.status |= HEADON_TRANSFER_REGION;
        }
        const glm::uvec4 tri = s.triangles[r.triangle];
        for (int k = 0; k < 3; ++k) r.mask += r.barycentric[k] * glm::dvec4(s.vertex_masks[tri[k]]);
    }
    return out;
}

Correspondence brute_force_closest(const TransferSurface& s, const glm::dvec3& p) {
    Correspondence r;
    r.distance = INFINITY;
    for (uint32_t t = 0; t < s.triangle_count(); ++t) {
        const glm::dvec3 w = closest_barycentric(p, corner(s, t, 0), corner(s, t, 1), corner(s, t, 2));
        const double d = glm::length(point_of(s, t, w) - p);
        if (d < r.distance) r.distance = d, r.triangle = t, r.barycentric = w;
    }
    return r;
}

std::vector<glm::dvec3> deltas(const face::FaceModel& model, const TransferSurface& s,
                               std::span<const Correspondence> correspondences, const glm::dmat3& rotation) {
    const size_t n = correspondences.size();
    std::vector<glm::dvec3> out(size_t(model.expression_count) * n, glm::dvec3(0.0));
    for (size_t i = 0; i < n; ++i) {
        const Correspondence& c = correspondences[i];
        if (!(c.status & HEADON_TRANSFER_REGION)) continue;
        const glm::uvec4 tri = s.triangles[c.triangle];
        for (uint32_t j = 0; j < model.expression_count; ++j) {
            glm::dvec3 d(0.0);
            for (int k = 0; k < 3; ++k) d += c.barycentric[k] * model.delta(model.identity_count + j, tri[k]);
            out[j * n + i] = rotation * d;
        }
    }
    return out;
}

}  // namespace headon::transfer::reference
