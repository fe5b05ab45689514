#include "compute/body/proxy_sections.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace headon::body {

std::vector<Section> cut_sections(const io::TriangleMesh& mesh, const glm::dmat4& frame_from_mesh, double first,
                                  double last, double step) {
    const size_t count = step > 0 && last >= first ? size_t(std::floor((last - first) / step + 1e-9)) + 1 : 0;
    std::vector<Section> sections(count);
    std::vector<glm::dvec2> sum(count, glm::dvec2(0.0));
    for (size_t s = 0; s < count; ++s) {
        sections[s].level = first + double(s) * step;
        sections[s].min = glm::dvec2(std::numeric_limits<double>::max());
        sections[s].max = glm::dvec2(std::numeric_limits<double>::lowest());
    }
    std::vector<glm::dvec3> p(mesh.positions.size());
    for (size_t i = 0; i < p.size(); ++i) p[i] = glm::dvec3(frame_from_mesh * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0));

    for (const glm::uvec3& t : mesh.triangles) {
        const glm::dvec3 a = p[t.x], b = p[t.y], c = p[t.z];
        const double lo = std::min({a.y, b.y, c.y}), hi = std::max({a.y, b.y, c.y});
        if (hi < first || lo > last || count == 0) continue;
        const size_t s0 = size_t(std::max(0.0, std::ceil((lo - first) / step)));
        for (size_t s = s0; s < count && sections[s].level <= hi; ++s) {
            const double y = sections[s].level;
            // The points where the plane crosses the triangle's edges (strictly: one end on each side).
            glm::dvec2 ends[2];
            int n = 0;
            const glm::dvec3 corner[3] = {a, b, c};
            for (int e = 0; e < 3 && n < 2; ++e) {
                const glm::dvec3 u = corner[e], v = corner[(e + 1) % 3];
                if ((u.y < y) == (v.y < y)) continue;
                const double f = (y - u.y) / (v.y - u.y);
                const glm::dvec3 q = u + f * (v - u);
                ends[n++] = {q.x, q.z};
            }
            if (n < 2) continue;
            const double length = glm::length(ends[1] - ends[0]);
            Section& section = sections[s];
            section.perimeter += length;
            sum[s] += length * 0.5 * (ends[0] + ends[1]);
            section.min = glm::min(section.min, glm::min(ends[0], ends[1]));
            section.max = glm::max(section.max, glm::max(ends[0], ends[1]));
        }
    }
    for (size_t s = 0; s < count; ++s) {
        if (sections[s].perimeter > 0) {
            sections[s].centroid = sum[s] / sections[s].perimeter;
        } else {
            sections[s].min = sections[s].max = glm::dvec2(0.0);
        }
    }
    return sections;
}

}  // namespace headon::body
