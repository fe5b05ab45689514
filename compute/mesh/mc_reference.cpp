#include "compute/mesh/mc_reference.h"

#include <array>

#include "compute/mesh/mc_table.h"

namespace headon::mesh::reference {

Mesh marching_cubes(const tsdf::reference::Volume& volume, double min_weight) {
    Mesh out;
    const double voxel_size = volume.params.voxel_size_m;
    const auto& table = mc_table();
    for (const auto& [b, block] : volume.blocks) {
        for (int i = 0; i < 512; ++i) {
            const glm::ivec3 voxel = b * 8 + glm::ivec3(i & 7, (i >> 3) & 7, i >> 6);
            const tsdf::reference::Voxel& here = block->voxels[i];
            for (int axis = 0; axis < 3; ++axis) {
                glm::ivec3 other = voxel;
                other[axis] += 1;
                const tsdf::reference::Voxel* there = volume.voxel(other);
                if (!there || here.weight < min_weight || there->weight < min_weight) continue;
                if ((here.tsdf < 0) == (there->tsdf < 0)) continue;
                const double s = here.tsdf / (here.tsdf - there->tsdf);
                glm::dvec3 p = glm::dvec3(voxel) + 0.5;
                p[axis] += s;
                out.vertices[{voxel, axis}] = p * voxel_size;
            }
            int pattern = 0;
            bool observed = true;
            for (int c = 0; c < 8; ++c) {
                const tsdf::reference::Voxel* v = volume.voxel(voxel + glm::ivec3(c & 1, (c >> 1) & 1, c >> 2));
                observed = observed && v && v->weight >= min_weight;
                if (v && v->tsdf < 0) pattern |= 1 << c;
            }
            if (!observed || pattern == 0 || pattern == 255) continue;
            for (int t = 0; t < k_mc_max_triangles && table[size_t(pattern) * k_mc_row + size_t(t) * 3] >= 0; ++t) {
                std::array<EdgeKey, 3> tri;
                for (int j = 0; j < 3; ++j) {
                    const int e = table[size_t(pattern) * k_mc_row + size_t(t) * 3 + j];
                    tri[j] = {voxel + mc_edge_origin(e), mc_edge_axis(e)};
                }
                out.triangles.push_back(tri);
            }
        }
    }
    return out;
}

}  // namespace headon::mesh::reference
