#include "compute/transfer/transfer_surface.h"

#include <string>

#include "common/transfer_interface.h"

namespace headon::transfer {

Result<TransferSurface> build_transfer_surface(const face::FaceModel& model, const std::vector<glm::dvec3>& posed,
                                               std::vector<glm::vec4> vertex_masks, const TransferParams& params) {
    if (posed.size() != model.vertex_count() || vertex_masks.size() != model.vertex_count())
        return make_error("transfer: the posed model has " + std::to_string(posed.size()) + " vertices, the model " +
                          std::to_string(model.vertex_count()));
    std::vector<uint8_t> searched(model.model_vertex_count, 0), carried(model.model_vertex_count, 0);
    for (const char* region : k_surface_regions) {
        const std::vector<uint32_t> vertices = model.region_vertices(region);
        if (vertices.empty()) return make_error(std::string("transfer: the face model has no region '") + region + "'");
        for (uint32_t v : vertices) searched[v] = 1;
    }
    for (uint32_t v : model.region_vertices(k_transfer_region)) carried[v] = 1;

    TransferSurface s;
    s.vertex_masks = std::move(vertex_masks);
    s.positions.reserve(posed.size());
    for (const glm::dvec3& p : posed) s.positions.emplace_back(glm::vec3(p), 1.0f);
    auto source = [&](uint32_t render_vertex) { return model.source_vertex[render_vertex]; };
    for (const glm::uvec3& t : model.triangles) {
        if (!searched[source(t.x)] || !searched[source(t.y)] || !searched[source(t.z)]) continue;
        const bool in_region = carried[source(t.x)] && carried[source(t.y)] && carried[source(t.z)];
        s.triangles.emplace_back(t, in_region ? HEADON_TRANSFER_TRIANGLE_IN_REGION : 0u);
    }

    // Points in model-vertex order; fans by counting, then filling (triangles ascending per point).
    std::vector<uint32_t> point_of(model.model_vertex_count, UINT32_MAX);
    std::vector<uint32_t> count;
    for (const glm::uvec4& t : s.triangles)
        for (int k = 0; k < 3; ++k) {
            const uint32_t m = source(t[k]);
            if (point_of[m] == UINT32_MAX) point_of[m] = 0;  // marked; numbered below
        }
    std::vector<glm::vec3> point_xyz;
    for (uint32_t m = 0; m < model.model_vertex_count; ++m)
        if (point_of[m] != UINT32_MAX) {
            point_of[m] = uint32_t(point_xyz.size());
            point_xyz.emplace_back(posed[m]);
            s.points.emplace_back(glm::vec3(posed[m]), 1.0f);
        }
    count.assign(point_xyz.size(), 0);
    auto corners = [&](const glm::uvec4& t, uint32_t out[3]) {
        // A triangle whose corners share a model vertex (none in ICT) is listed once per point.
        uint32_t n = 0;
        for (int k = 0; k < 3; ++k) {
            const uint32_t p = point_of[source(t[k])];
            bool seen = false;
            for (uint32_t j = 0; j < n; ++j) seen = seen || out[j] == p;
            if (!seen) out[n++] = p;
        }
        return n;
    };
    uint32_t c[3];
    for (const glm::uvec4& t : s.triangles)
        for (uint32_t k = 0, n = corners(t, c); k < n; ++k) ++count[c[k]];
    s.fan_ranges.resize(point_xyz.size());
    uint32_t first = 0;
    for (size_t p = 0; p < point_xyz.size(); ++p) {
        s.fan_ranges[p] = {first, 0u};
        first += count[p];
    }
    s.fan_triangles.resize(first);
    for (uint32_t t = 0; t < s.triangles.size(); ++t)
        for (uint32_t k = 0, n = corners(s.triangles[t], c); k < n; ++k) {
            glm::uvec2& range = s.fan_ranges[c[k]];
            s.fan_triangles[range.x + range.y++] = t;
        }

    auto grid = facefit::build_proxy_grid(point_xyz, params.search_radius_m);
    if (!grid) return make_error("transfer: " + grid.error().reason);
    s.grid = std::move(*grid);
    return s;
}

}  // namespace headon::transfer
