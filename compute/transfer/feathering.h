#pragma once
// The CPU half of the transfer (issue 9 item 4): how far inside the transfer region each proxy
// vertex lies, measured along the proxy's edges (Dijkstra from the region's border), the feather
// weight that fades the displacements toward that border, and 1-ring smoothing of the carried masks.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace headon::transfer {

// The proxy's edges as neighbour lists (CSR), each undirected edge once per end.
struct MeshAdjacency {
    std::vector<uint32_t> start;       // vertex_count + 1
    std::vector<uint32_t> neighbours;  // ascending per vertex, no duplicates

    std::span<const uint32_t> of(uint32_t v) const { return {neighbours.data() + start[v], start[v + 1] - start[v]}; }
};
MeshAdjacency build_adjacency(std::span<const glm::uvec3> triangles, uint32_t vertex_count);

// For each vertex inside the region: the shortest edge-path length to a vertex outside it (the
// outside vertices next to the region are the sources, at 0); 0 outside; +∞ inside a component of
// the mesh that has no vertex outside the region (a mesh hole's rim is not a border: nothing there
// stays still, so nothing there cracks).
std::vector<double> distance_to_border(const MeshAdjacency& adjacency, std::span<const glm::vec3> positions,
                                       const std::vector<bool>& inside);

// smoothstep(0, width, distance): 0 at the border, 1 from `width` inward, C¹ at both ends.
float feather_weight(double distance_m, double width_m);

// `rounds` rounds of replacing each value by the mean over the vertex and its neighbours.
void smooth_one_ring(const MeshAdjacency& adjacency, std::vector<float>& values, int rounds);

}  // namespace headon::transfer
