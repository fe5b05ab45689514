#pragma once
// CPU reference of marching cubes (glsl/mesh/*.comp) in double on a reference TSDF volume: the same
// vertices (one per crossing grid edge, keyed by owner voxel and axis) and the same triangles.
#include <map>
#include <vector>

#include <glm/glm.hpp>

#include "compute/tsdf/tsdf_reference.h"

namespace headon::mesh::reference {

struct EdgeKey {
    glm::ivec3 voxel;
    int axis;
    bool operator<(const EdgeKey& o) const {
        if (voxel.x != o.voxel.x) return voxel.x < o.voxel.x;
        if (voxel.y != o.voxel.y) return voxel.y < o.voxel.y;
        if (voxel.z != o.voxel.z) return voxel.z < o.voxel.z;
        return axis < o.axis;
    }
    bool operator==(const EdgeKey& o) const { return voxel == o.voxel && axis == o.axis; }
};

struct Mesh {
    std::map<EdgeKey, glm::dvec3> vertices;        // metres
    std::vector<std::array<EdgeKey, 3>> triangles;  // wound as the GPU winds them
};

Mesh marching_cubes(const tsdf::reference::Volume& volume, double min_weight);

}  // namespace headon::mesh::reference
