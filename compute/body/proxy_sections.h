#pragma once
// Horizontal cross-sections of a mesh in a given frame (the fitted head's: x right, y down, z
// forward). The skeleton is placed from these (skeleton.h): the neck's narrowest section, the level
// where the neck widens into the shoulders, the torso's section at the chest.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "engine/io/mesh_file.h"

namespace headon::body {

// What the plane y = level cuts out of the mesh, in the frame's coordinates.
struct Section {
    double level = 0;          // y, metres
    double perimeter = 0;      // total length of the cut segments, metres (0: the plane misses the mesh)
    glm::dvec2 min{0}, max{0};  // (x, z) extents of the cut
    glm::dvec2 centroid{0};     // (x, z): the cut's length-weighted centre (independent of vertex density)
    double width() const { return max.x - min.x; }
    double depth() const { return max.y - min.y; }
};

// Sections of `mesh` at levels first, first + step, … ≤ last, the mesh taken into the frame by
// `frame_from_mesh` (rigid). Triangles lying in a plane or touching it at one corner add nothing.
std::vector<Section> cut_sections(const io::TriangleMesh& mesh, const glm::dmat4& frame_from_mesh, double first,
                                  double last, double step);

}  // namespace headon::body
