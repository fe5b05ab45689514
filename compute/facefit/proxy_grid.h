#pragma once
// A uniform grid over the proxy's vertices for the face fit's closest-point search on the GPU
// (glsl/facefit/closest_points.comp). The proxy does not move during calibration, so the grid is
// built once on the CPU, as compressed cell lists, and searched on the GPU every iteration.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "common/facefit_interface.h"
#include "engine/util/result.h"

namespace headon::facefit {

struct ProxyGrid {
    shader::ProxyGridInfo info{};
    std::vector<uint32_t> cell_start;     // cells + 1 entries
    std::vector<uint32_t> cell_vertices;  // vertex indices, cell by cell, ascending within a cell

    uint32_t cell_count() const { return info.size_x * info.size_y * info.size_z; }
};

// Cells of `cell_m` (≥ the largest search distance, so that the 27 cells around a point hold every
// vertex within reach) over the bounding box of `points`, one cell of margin on every side.
// Errors: no points, a cell size that is not positive, or a grid of more than `max_cells` cells.
Result<ProxyGrid> build_proxy_grid(std::span<const glm::vec3> points, float cell_m, uint32_t max_cells = 1u << 24);

}  // namespace headon::facefit
