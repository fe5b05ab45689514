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

}  // namespace headon::facefit
