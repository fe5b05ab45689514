// Point-to-mesh distances (compute/mesh/mesh_distance.h): the closed-form point-triangle distance in
// each region, and the k-d-tree search against brute force over every triangle.
#include <random>

#include <gtest/gtest.h>

#include "compute/mesh/mesh_distance.h"

using namespace headon;
using namespace headon::mesh;

TEST(MeshDistance, PointTriangleRegions) {
    const glm::dvec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    EXPECT_NEAR(point_triangle_distance({0.2, 0.2, 0.5}, a, b, c), 0.5, 1e-15);     // above the inside
    EXPECT_NEAR(point_triangle_distance({0.2, 0.2, -0.3}, a, b, c), 0.3, 1e-15);    // below
    EXPECT_NEAR(point_triangle_distance({0.5, -1.0, 0.0}, a, b, c), 1.0, 1e-15);    // edge ab
    EXPECT_NEAR(point_triangle_distance({1.0, 1.0, 0.0}, a, b, c), std::sqrt(0.5), 1e-15);  // edge bc
    EXPECT_NEAR(point_triangle_distance({-1, -1, 1}, a, b, c), std::sqrt(3.0), 1e-15);      // corner a
    EXPECT_NEAR(point_triangle_distance({2, 0, 0}, a, b, c), 1.0, 1e-15);           // corner b
    // Degenerate (collinear) triangle: the distance to its segments.
    EXPECT_NEAR(point_triangle_distance({0.5, 1, 0}, a, b, {2, 0, 0}), 1.0, 1e-15);
    EXPECT_NEAR(point_triangle_distance({3, 0, 0}, a, a, a), 3.0, 1e-15);
}

TEST(MeshDistance, MatchesBruteForceWithLongAndTinyTriangles) {
    // A bumpy grid (small triangles) plus a few long slivers and an unreferenced far vertex.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    io::TriangleMesh mesh;
    const int n = 30;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            mesh.positions.emplace_back(float(i) / n, float(j) / n, 0.02f * float(u(rng)));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t v = uint32_t(j * (n + 1) + i);
            mesh.triangles.emplace_back(v, v + 1, v + n + 2);
            mesh.triangles.emplace_back(v, v + n + 2, v + n + 1);
        }
    const uint32_t base = uint32_t(mesh.positions.size());
    mesh.positions.emplace_back(-2.0f, 0.5f, 0.3f);
    mesh.positions.emplace_back(3.0f, 0.5f, 0.3f);
    mesh.positions.emplace_back(0.5f, 0.51f, 0.31f);
    mesh.triangles.emplace_back(base, base + 1, base + 2);  // a 5 m sliver above the grid
    mesh.positions.emplace_back(0.5f, 0.5f, 0.05f);         // referenced by no triangle: ignored
    const MeshDistance distance(mesh);
    EXPECT_NEAR(distance.longest_edge(), 5.0, 1e-3);
    for (int s = 0; s < 500; ++s) {
        const glm::dvec3 p(1.5 * u(rng) + 0.5, 1.5 * u(rng) + 0.5, 0.6 * u(rng));
        double brute = 1e300;
        for (const auto& t : mesh.triangles)
            brute = std::min(brute, point_triangle_distance(p, mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z]));
        ASSERT_NEAR(distance.distance(p), brute, 1e-12) << "point " << p.x << ", " << p.y << ", " << p.z;
    }
}

TEST(MeshDistance, Stats) {
    std::vector<double> d;
    for (int i = 1; i <= 100; ++i) d.push_back(double(i));
    const DistanceStats s = distance_stats(d);
    EXPECT_EQ(s.count, 100u);
    EXPECT_DOUBLE_EQ(s.mean, 50.5);
    EXPECT_DOUBLE_EQ(s.p95, 95.0);
    EXPECT_DOUBLE_EQ(s.max, 100.0);
    EXPECT_EQ(distance_stats({}).count, 0u);
}
