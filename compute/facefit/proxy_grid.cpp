#include "compute/facefit/proxy_grid.h"

#include <cmath>
#include <string>

namespace headon::facefit {

Result<ProxyGrid> build_proxy_grid(std::span<const glm::vec3> points, float cell_m, uint32_t max_cells) {
    if (points.empty()) return make_error("face fit: the proxy has no vertices");
    if (!(cell_m > 0.0f) || !std::isfinite(cell_m))
        return make_error("face fit: the grid cell size must be positive, got " + std::to_string(cell_m));
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const glm::vec3& p : points) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return make_error("face fit: the proxy has a vertex that is not finite");
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    ProxyGrid grid;
    const glm::vec3 origin = lo - cell_m;
    const glm::uvec3 size = glm::uvec3(glm::floor((hi - origin) / cell_m)) + 2u;
    if (double(size.x) * size.y * size.z > max_cells)
        return make_error("face fit: a proxy of " + std::to_string(hi.x - lo.x) + " × " + std::to_string(hi.y - lo.y) +
                          " × " + std::to_string(hi.z - lo.z) + " m needs more than " + std::to_string(max_cells) +
                          " grid cells of " + std::to_string(cell_m) + " m");
    grid.info.origin = glm::vec4(origin, cell_m);
    grid.info.size_x = size.x;
    grid.info.size_y = size.y;
    grid.info.size_z = size.z;
    grid.info.vertex_count = uint32_t(points.size());

    auto cell_of = [&](const glm::vec3& p) {
        const glm::uvec3 c(glm::floor((p - origin) / cell_m));
        return (c.z * size.y + c.y) * size.x + c.x;
    };
    grid.cell_start.assign(grid.cell_count() + 1, 0);
    for (const glm::vec3& p : points) ++grid.cell_start[cell_of(p) + 1];
    for (size_t c = 1; c < grid.cell_start.size(); ++c) grid.cell_start[c] += grid.cell_start[c - 1];
    std::vector<uint32_t> fill(grid.cell_start.begin(), grid.cell_start.end() - 1);
    grid.cell_vertices.resize(points.size());
    for (uint32_t v = 0; v < points.size(); ++v) grid.cell_vertices[fill[cell_of(points[v])]++] = v;
    return grid;
}

ProxyAdjacency build_proxy_adjacency(uint32_t vertex_count, std::span<const glm::uvec3> triangles) {
    ProxyAdjacency out;
    std::vector<uint32_t> counts(vertex_count, 0);
    for (const glm::uvec3& t : triangles)
        for (int k = 0; k < 3; ++k) ++counts[t[k]];
    out.ranges.resize(vertex_count);
    uint32_t first = 0;
    for (uint32_t v = 0; v < vertex_count; ++v) {
        out.ranges[v] = {first, 0};
        first += counts[v];
    }
    out.triangles.resize(first);
    for (uint32_t t = 0; t < triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            glm::uvec2& r = out.ranges[triangles[t][k]];
            out.triangles[r.x + r.y++] = t;
        }
    return out;
}

glm::dvec3 closest_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                               glm::dvec3& weights) {
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return weights = {1, 0, 0}, a;
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return weights = {0, 1, 0}, b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double v = d1 / (d1 - d3);
        weights = {1 - v, v, 0};
        return a + v * ab;
    }
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return weights = {0, 0, 1}, c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double w = d2 / (d2 - d6);
        weights = {1 - w, 0, w};
        return a + w * ac;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        weights = {0, 1 - w, w};
        return b + w * (c - b);
    }
    const double denominator = 1.0 / (va + vb + vc);
    const double v = vb * denominator, w = vc * denominator;
    weights = {1 - v - w, v, w};
    return a + ab * v + ac * w;
}

}  // namespace headon::facefit
