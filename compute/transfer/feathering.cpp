#include "compute/transfer/feathering.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <utility>

namespace headon::transfer {

MeshAdjacency build_adjacency(std::span<const glm::uvec3> triangles, uint32_t vertex_count) {
    std::vector<std::pair<uint32_t, uint32_t>> edges;
    edges.reserve(triangles.size() * 6);
    for (const glm::uvec3& t : triangles)
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = t[k], b = t[(k + 1) % 3];
            if (a == b || a >= vertex_count || b >= vertex_count) continue;
            edges.emplace_back(a, b);
            edges.emplace_back(b, a);
        }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    MeshAdjacency adjacency;
    adjacency.start.assign(vertex_count + 1, 0);
    for (const auto& e : edges) ++adjacency.start[e.first + 1];
    for (uint32_t v = 0; v < vertex_count; ++v) adjacency.start[v + 1] += adjacency.start[v];
    adjacency.neighbours.reserve(edges.size());
    for (const auto& e : edges) adjacency.neighbours.push_back(e.second);
    return adjacency;
}

std::vector<double> distance_to_border(const MeshAdjacency& adjacency, std::span<const glm::vec3> positions,
                                       const std::vector<bool>& inside) {
    const size_t n = positions.size();
    std::vector<double> distance(n, INFINITY);
    using Item = std::pair<double, uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    for (uint32_t v = 0; v < n; ++v) {
        if (inside[v]) continue;
        distance[v] = 0;
        for (uint32_t u : adjacency.of(v))
            if (inside[u]) {
                queue.emplace(0.0, v);
                break;
            }
    }
    while (!queue.empty()) {
        const auto [d, v] = queue.top();
        queue.pop();
        if (d > distance[v]) continue;
        for (uint32_t u : adjacency.of(v)) {
            if (!inside[u]) continue;
            const double du = d + double(glm::length(positions[u] - positions[v]));
            if (du < distance[u]) {
                distance[u] = du;
                queue.emplace(du, u);
            }
        }
    }
    return distance;
}

float feather_weight(double distance_m, double width_m) {
    if (!(width_m > 0)) return distance_m > 0 ? 1.0f : 0.0f;
    const double x = std::clamp(distance_m / width_m, 0.0, 1.0);
    return float(x * x * (3.0 - 2.0 * x));
}

void smooth_one_ring(const MeshAdjacency& adjacency, std::vector<float>& values, int rounds) {
    std::vector<float> next(values.size());
    for (int r = 0; r < rounds; ++r) {
        for (uint32_t v = 0; v < values.size(); ++v) {
            double sum = values[v];
            const auto ring = adjacency.of(v);
            for (uint32_t u : ring) sum += values[u];
            next[v] = float(sum / double(ring.size() + 1));
        }
        values.swap(next);
    }
}

}  // namespace headon::transfer
