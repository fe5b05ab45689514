#pragma once
// The fitted, posed face model as the surface the proxy's vertices are matched against (issue 9
// item 4), built once on the CPU and searched on the GPU (glsl/transfer/correspondences.comp): the
// outer surface (face, head and neck, eyeballs — what the synthetic studio draws and a depth camera
// sees; not the mouth interior or the sockets behind the skin), a grid over its vertices, and per
// vertex the triangles around it.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "compute/face/face_model.h"
#include "compute/facefit/proxy_grid.h"
#include "compute/transfer/transfer_params.h"
#include "engine/util/result.h"

namespace headon::transfer {

struct TransferSurface {
    std::vector<glm::vec4> positions;     // every render vertex, proxy space (w = 1)
    std::vector<glm::uvec4> triangles;    // the surface's triangles (render vertices), w: HEADON_TRANSFER_TRIANGLE_*
    std::vector<glm::vec4> vertex_masks;  // per render vertex (model_masks.h)
    // Search points: the model vertices the surface's triangles use (seam copies once), each with
    // the surface triangles that touch it, ascending.
    std::vector<glm::vec4> points;
    std::vector<glm::uvec2> fan_ranges;  // per point: (first, count) into fan_triangles
    std::vector<uint32_t> fan_triangles;
    facefit::ProxyGrid grid;             // over points, cells of TransferParams::search_radius_m

    uint32_t triangle_count() const { return uint32_t(triangles.size()); }
};

// The model's regions searched, and the one whose displacements are carried (ICT's face: the
// expressions move nothing outside it, and the head, neck and eyeballs are matched so that a
// proxy vertex there is not mistaken for a face point).
inline constexpr const char* k_surface_regions[] = {"face", "head_and_neck", "eyeball_left", "eyeball_right"};
inline constexpr const char* k_transfer_region = "face";

// `posed`: the model's render vertices in proxy space; `vertex_masks`: per render vertex.
// Errors: wrong sizes, a model without the regions above, a grid too large.
Result<TransferSurface> build_transfer_surface(const face::FaceModel& model, const std::vector<glm::dvec3>& posed,
                                               std::vector<glm::vec4> vertex_masks, const TransferParams& params);

}  // namespace headon::transfer
