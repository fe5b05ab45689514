// The derived marching-cubes table: at most 5 triangles per pattern, only crossing edges used,
// and the winding points from inside (tsdf < 0) to outside.
#include <gtest/gtest.h>

#include "compute/mesh/mc_table.h"

using namespace headon::mesh;

namespace {

glm::dvec3 edge_midpoint(int e) {
    glm::dvec3 p(mc_edge_origin(e));
    p[mc_edge_axis(e)] += 0.5;
    return p;
}

int triangle_count(int pattern) {
    int n = 0;
    while (n < k_mc_max_triangles && mc_table()[size_t(pattern) * k_mc_row + size_t(n) * 3] >= 0) ++n;
    return n;
}

}  // namespace

TEST(MarchingCubesTable, WindingPointsOutward) {
    // Corner 0 inside: the one triangle faces away from it, toward (1, 1, 1).
    ASSERT_EQ(triangle_count(1), 1);
    const auto* t = &mc_table()[size_t(1) * k_mc_row];
    glm::dvec3 a = edge_midpoint(t[0]), b = edge_midpoint(t[1]), c = edge_midpoint(t[2]);
    EXPECT_GT(glm::dot(glm::cross(b - a, c - a), glm::dvec3(1, 1, 1)), 0.0);
    // The x = 0 half inside (corners 0, 2, 4, 6): two triangles facing +x.
    ASSERT_EQ(triangle_count(0b01010101), 2);
    for (int i = 0; i < 2; ++i) {
        t = &mc_table()[size_t(0b01010101) * k_mc_row + size_t(i) * 3];
        a = edge_midpoint(t[0]), b = edge_midpoint(t[1]), c = edge_midpoint(t[2]);
        EXPECT_GT(glm::cross(b - a, c - a).x, 0.0);
    }
}

TEST(MarchingCubesTable, EveryPatternIsClosedAndBounded) {
    EXPECT_EQ(triangle_count(0), 0);
    EXPECT_EQ(triangle_count(255), 0);
    for (int p = 1; p < 255; ++p) {
        const int n = triangle_count(p);
        EXPECT_GE(n, 1) << p;
        EXPECT_LE(n, k_mc_max_triangles) << p;
        // Every edge used has one end inside and one outside.
        for (int i = 0; i < 3 * n; ++i) {
            const int e = mc_table()[size_t(p) * k_mc_row + size_t(i)];
            const glm::ivec3 o = mc_edge_origin(e);
            glm::ivec3 q = o;
            q[mc_edge_axis(e)] += 1;
            const bool in0 = (p >> (o.x + 2 * o.y + 4 * o.z)) & 1, in1 = (p >> (q.x + 2 * q.y + 4 * q.z)) & 1;
            EXPECT_NE(in0, in1) << "pattern " << p << " edge " << e;
        }
    }
}
