// Mesh cleanup through OpenMesh (compute/mesh/mesh_cleanup.h): small components dropped, holes
// filled with the surrounding orientation, vertex normals, non-manifold triangles kept apart.
#include <gtest/gtest.h>

#include "compute/mesh/mesh_cleanup.h"

using namespace headon;
using namespace headon::mesh;

namespace {

// An n×n grid of quads in z = 0, counter-clockwise seen from +z; `skip` (a quad index) is left out.
void add_grid(io::TriangleMesh& mesh, int n, glm::vec3 origin, int skip = -1) {
    const uint32_t base = uint32_t(mesh.positions.size());
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) mesh.positions.push_back(origin + glm::vec3(float(i), float(j), 0.0f) * 0.01f);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            if (j * n + i == skip) continue;
            const uint32_t v = base + uint32_t(j * (n + 1) + i);
            mesh.triangles.emplace_back(v, v + 1, v + uint32_t(n) + 2);
            mesh.triangles.emplace_back(v, v + uint32_t(n) + 2, v + uint32_t(n) + 1);
        }
}

}  // namespace

TEST(MeshCleanup, DropsSmallComponentsAndComputesNormals) {
    io::TriangleMesh mesh;
    add_grid(mesh, 20, {0, 0, 0});    // 800 triangles
    add_grid(mesh, 3, {1, 1, 1});     // 18 triangles: a speck
    mesh.positions.emplace_back(5, 5, 5);  // unreferenced
    auto stats = cleanup_mesh(mesh, {.min_component_triangles = 100});
    ASSERT_TRUE(stats) << stats.error().reason;
    EXPECT_EQ(stats->components, 2u);
    EXPECT_EQ(stats->components_dropped, 1u);
    EXPECT_EQ(stats->triangles_dropped, 18u);
    EXPECT_EQ(mesh.triangles.size(), 800u);
    EXPECT_EQ(mesh.positions.size(), 21u * 21u);
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    for (const auto& n : mesh.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
    for (const auto& p : mesh.positions) EXPECT_LT(p.z, 0.5f);
}

TEST(MeshCleanup, FillsSmallHolesOnly) {
    io::TriangleMesh mesh;
    add_grid(mesh, 10, {0, 0, 0}, 55);  // one interior quad missing: a 4-edge hole
    auto stats = cleanup_mesh(mesh, {.min_component_triangles = 1, .max_hole_edges = 8});
    ASSERT_TRUE(stats) << stats.error().reason;
    EXPECT_EQ(stats->holes_filled, 1u);  // the 40-edge outer boundary stays open
    EXPECT_EQ(mesh.triangles.size(), 198u + 4u);
    for (const auto& t : mesh.triangles) {  // the fan keeps the grid's orientation
        const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
        EXPECT_GT(glm::cross(b - a, c - a).z, 0.0f);
    }
    io::TriangleMesh unfilled;
    add_grid(unfilled, 10, {0, 0, 0}, 55);
    auto none = cleanup_mesh(unfilled, {.min_component_triangles = 1});
    ASSERT_TRUE(none);
    EXPECT_EQ(none->holes_filled, 0u);
    EXPECT_EQ(unfilled.triangles.size(), 198u);
}

TEST(MeshCleanup, KeepsNonManifoldTrianglesApartAndRefusesBadMeshes) {
    io::TriangleMesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
    mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};  // three triangles on edge 0–1
    auto stats = cleanup_mesh(mesh, {.min_component_triangles = 1});
    ASSERT_TRUE(stats) << stats.error().reason;
    EXPECT_EQ(stats->non_manifold, 1u);
    EXPECT_EQ(mesh.triangles.size(), 3u);
    io::TriangleMesh bad;
    bad.positions = {{0, 0, 0}};
    bad.triangles = {{0, 1, 2}};
    EXPECT_FALSE(cleanup_mesh(bad));
}
