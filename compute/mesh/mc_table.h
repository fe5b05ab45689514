#pragma once
// The marching-cubes case table, derived at start-up rather than transcribed: for each of the 256
// inside/outside patterns of a cube's corners, the iso-contour is traced face by face (on a face
// with four crossings the inside corners are kept apart, a rule that depends only on the face, so
// neighbouring cubes agree and the mesh has no cracks) and the resulting loops are fanned into
// triangles wound so that cross(b − a, c − a) points from inside (tsdf < 0) to outside.
//
// Corners: c = x + 2y + 4z. Edges: e = 4a + (bit of axis (a+1)%3) + 2·(bit of axis (a+2)%3) of the
// edge's lower corner, for the edge along axis a.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace headon::mesh {

constexpr int k_mc_max_triangles = 5;  // the most any pattern produces (checked when the table is built)
constexpr int k_mc_row = 16;           // entries per pattern: 3 per triangle, −1 terminated

// 256 rows of k_mc_row edge indices (−1 = end).
const std::array<int32_t, 256 * k_mc_row>& mc_table();

// The lower corner (offset in voxels) and axis of edge e.
glm::ivec3 mc_edge_origin(int e);
inline int mc_edge_axis(int e) { return e / 4; }

}  // namespace headon::mesh
