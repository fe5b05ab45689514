#include "compute/mesh/mesh_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nanoflann.hpp>

#include "engine/util/statistics.h"

namespace headon::mesh {

namespace {

double segment_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

}  // namespace

double point_triangle_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double n2 = glm::dot(n, n);
    const double scale = std::max({glm::dot(b - a, b - a), glm::dot(c - a, c - a), glm::dot(c - b, c - b)});
    if (n2 > 1e-24 * scale * scale) {
        // The projection onto the plane, in barycentric coordinates: inside → the plane distance.
        const glm::dvec3 q = p - a;
        const double u = glm::dot(glm::cross(q, c - a), n) / n2;  // weight of b
        const double v = glm::dot(glm::cross(b - a, q), n) / n2;  // weight of c
        if (u >= 0 && v >= 0 && u + v <= 1) return std::abs(glm::dot(q, n)) / std::sqrt(n2);
    }
    // Outside (or degenerate): the closest point lies on the boundary.
    return std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
}

struct MeshDistance::Tree {
    struct Points {
        const std::vector<glm::dvec3>* positions;
        size_t kdtree_get_point_count() const { return positions->size(); }
        double kdtree_get_pt(size_t i, size_t dim) const { return (*positions)[i][int(dim)]; }
        template <class Box>
        bool kdtree_get_bbox(Box&) const { return false; }
    };
    using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Points>, Points, 3, uint32_t>;
    Points points;
    Index index;
    explicit Tree(const std::vector<glm::dvec3>& positions)
        : points{&positions}, index(3, points, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
};

MeshDistance::MeshDistance(const io::TriangleMesh& mesh) : m_triangles(mesh.triangles) {
    m_positions.reserve(mesh.positions.size());
    for (const auto& p : mesh.positions) m_positions.emplace_back(p);
    m_first.assign(m_positions.size() + 1, 0);
    for (const auto& t : m_triangles)
        for (int k = 0; k < 3; ++k) ++m_first[t[k] + 1];
    for (size_t i = 0; i < m_positions.size(); ++i) m_first[i + 1] += m_first[i];
    m_incident.resize(m_first.back());
    std::vector<uint32_t> fill(m_first.begin(), m_first.end() - 1);
    for (uint32_t t = 0; t < m_triangles.size(); ++t) {
        const glm::uvec3 tri = m_triangles[t];
        for (int k = 0; k < 3; ++k) m_incident[fill[tri[k]]++] = t;
        const glm::dvec3 a = m_positions[tri.x], b = m_positions[tri.y], c = m_positions[tri.z];
        m_longest_edge = std::max({m_longest_edge, glm::length(b - a), glm::length(c - b), glm::length(a - c)});
    }
    // Only vertices with triangles bound the distance to the surface.
    for (uint32_t v = 0; v < m_positions.size(); ++v)
        if (m_first[v + 1] > m_first[v]) {
            m_tree_points.push_back(m_positions[v]);
            m_tree_ids.push_back(v);
        }
    m_tree = std::make_unique<Tree>(m_tree_points);
}

MeshDistance::~MeshDistance() = default;

double MeshDistance::distance(const glm::dvec3& p) const {
    const double query[3] = {p.x, p.y, p.z};
    uint32_t nearest = 0;
    double nearest_d2 = 0;
    if (m_tree->index.knnSearch(query, 1, &nearest, &nearest_d2) == 0) return std::numeric_limits<double>::infinity();
    const double radius = std::sqrt(nearest_d2) + m_longest_edge;
    std::vector<std::pair<uint32_t, double>> found;
    m_tree->index.radiusSearch(query, radius * radius * (1 + 1e-12), found, nanoflann::SearchParams(32, 0, false));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [i, d2] : found) {
        const uint32_t v = m_tree_ids[i];
        for (uint32_t k = m_first[v]; k < m_first[v + 1]; ++k) {
            const glm::uvec3 t = m_triangles[m_incident[k]];
            const double d = point_triangle_distance(p, m_positions[t.x], m_positions[t.y], m_positions[t.z]);
            best = std::min(best, d);
        }
    }
    return best;
}

DistanceStats distance_stats(std::vector<double> distances) {
    DistanceStats s;
    s.count = distances.size();
    if (distances.empty()) return s;
    s.mean = mean(distances);
    s.p95 = quantile(distances, 0.95);
    s.max = *std::max_element(distances.begin(), distances.end());
    return s;
}

}  // namespace headon::mesh
