#pragma once
// Exact distances from points to a triangle mesh, for evaluation against ground truth (CPU, double).
//
// Candidates come from nanoflann's k-d tree over the mesh's vertices: with d_v the distance to the
// nearest vertex, the closest triangle has a vertex within d_v + L of the point (L the mesh's longest
// edge: every point of a triangle lies within its longest edge of each of its corners), so the
// triangles around the vertices found by a radius search of d_v + L hold the exact answer. Long
// edges only make the search slower, never wrong. Vertices without triangles are ignored.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "engine/io/mesh_file.h"

namespace headon::mesh {

// The distance from p to the triangle (a, b, c), closed; a degenerate triangle counts as its edges.
double point_triangle_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

class MeshDistance {
public:
    // The mesh must have at least one triangle (validate_mesh first); it is copied.
    explicit MeshDistance(const io::TriangleMesh& mesh);
    ~MeshDistance();
    MeshDistance(const MeshDistance&) = delete;
    MeshDistance& operator=(const MeshDistance&) = delete;

    double distance(const glm::dvec3& p) const;
    double longest_edge() const { return m_longest_edge; }

private:
    struct Tree;
    std::vector<glm::dvec3> m_positions;
    std::vector<glm::uvec3> m_triangles;
    std::vector<uint32_t> m_first, m_incident;  // vertex → incident triangles (CSR)
    std::vector<glm::dvec3> m_tree_points;      // the vertices that have triangles
    std::vector<uint32_t> m_tree_ids;
    double m_longest_edge = 0;
    std::unique_ptr<Tree> m_tree;
};

// Mean, 95th percentile (nearest rank) and maximum of a list of distances; zeros when it is empty.
struct DistanceStats {
    size_t count = 0;
    double mean = 0, p95 = 0, max = 0;
};
DistanceStats distance_stats(std::vector<double> distances);

}  // namespace headon::mesh
