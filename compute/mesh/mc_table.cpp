#include "compute/mesh/mc_table.h"

#include <cstdio>
#include <cstdlib>

namespace headon::mesh {

namespace {

glm::ivec3 corner_offset(int c) { return {c & 1, (c >> 1) & 1, c >> 2}; }

int edge_between(int c1, int c2) {
    const glm::ivec3 a = corner_offset(c1), b = corner_offset(c2);
    const glm::ivec3 lo = glm::min(a, b);
    int axis = 0;
    for (int i = 0; i < 3; ++i)
        if (a[i] != b[i]) axis = i;
    return 4 * axis + lo[(axis + 1) % 3] + 2 * lo[(axis + 2) % 3];
}

std::array<int32_t, 256 * k_mc_row> build() {
    std::array<int32_t, 256 * k_mc_row> table;
    table.fill(-1);
    for (int pattern = 0; pattern < 256; ++pattern) {
        int next[12];
        for (int& n : next) n = -1;
        for (int axis = 0; axis < 3; ++axis)
            for (int side = 0; side < 2; ++side) {
                // The face's corners counter-clockwise seen from outside the cube: (u, v, axis) is
                // right-handed, so (0,0),(1,0),(1,1),(0,1) in (u, v) is counter-clockwise seen from
                // +axis; the face at side 0 looks toward −axis, so its order is reversed.
                const int u = (axis + 1) % 3, v = (axis + 2) % 3;
                int q[4];
                const int uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
                for (int i = 0; i < 4; ++i) {
                    const int j = side ? i : 3 - i;
                    glm::ivec3 p(0);
                    p[axis] = side;
                    p[u] = uv[j][0];
                    p[v] = uv[j][1];
                    q[i] = p.x + 2 * p.y + 4 * p.z;
                }
                bool in[4];
                for (int i = 0; i < 4; ++i) in[i] = (pattern >> q[i]) & 1;
                // Every run of inside corners (counter-clockwise) gives one segment from the edge
                // where the run is left to the edge where it is entered: the inside on its left.
                for (int start = 0; start < 4; ++start) {
                    if (!in[start] || in[(start + 3) % 4]) continue;
                    int end = start;
                    while (in[(end + 1) % 4]) end = (end + 1) % 4;
                    const int entry = edge_between(q[(start + 3) % 4], q[start]);
                    const int exit = edge_between(q[end], q[(end + 1) % 4]);
                    next[exit] = entry;
                }
            }
        int written = 0;
        bool visited[12] = {};
        for (int e = 0; e < 12; ++e) {
            if (next[e] < 0 || visited[e]) continue;
            std::vector<int> loop;
            for (int f = e; !visited[f]; f = next[f]) {
                visited[f] = true;
                loop.push_back(f);
                if (next[f] < 0) {
                    std::fprintf(stderr, "headon: marching-cubes table: open contour in pattern %d\n", pattern);
                    std::abort();
                }
            }
            for (size_t i = 1; i + 1 < loop.size(); ++i) {
                if (written >= k_mc_max_triangles) {
                    std::fprintf(stderr, "headon: marching-cubes table: pattern %d needs more than %d triangles\n",
                                 pattern, k_mc_max_triangles);
                    std::abort();
                }
                // Reversed fan: the traced loops run clockwise seen from outside the surface.
                table[size_t(pattern) * k_mc_row + size_t(written) * 3 + 0] = loop[0];
                table[size_t(pattern) * k_mc_row + size_t(written) * 3 + 1] = loop[i + 1];
                table[size_t(pattern) * k_mc_row + size_t(written) * 3 + 2] = loop[i];
                ++written;
            }
        }
    }
    return table;
}

}  // namespace

const std::array<int32_t, 256 * k_mc_row>& mc_table() {
    static const std::array<int32_t, 256 * k_mc_row> table = build();
    return table;
}

glm::ivec3 mc_edge_origin(int e) {
    const int axis = e / 4, bits = e % 4;
    glm::ivec3 o(0);
    o[(axis + 1) % 3] = bits & 1;
    o[(axis + 2) % 3] = bits >> 1;
    return o;
}

}  // namespace headon::mesh
