#pragma once
// CPU reference of the transfer's GPU passes (glsl/transfer/*), in double: the same algorithm as the
// kernels — the nearest search point in the grid's 27 cells, then the closest point on its
// triangles — so that `headon conformance` compares like with like; and a brute-force closest point
// over every triangle, which the unit tests hold the grid search against.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "compute/face/face_model.h"
#include "compute/transfer/transfer_surface.h"

namespace headon::transfer::reference {

// Barycentric weights of the point of triangle (a, b, c) closest to p (a degenerate triangle: (1, 0, 0)).
glm::dvec3 closest_barycentric(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

struct Correspondence {
    glm::dvec3 barycentric{0.0};
    double distance = 0;
    uint32_t triangle = UINT32_MAX;
    uint32_t status = 0;     // HEADON_TRANSFER_* bits
    glm::dvec4 mask{0.0};    // the surface's vertex masks at the point (every point found)
};

// Per proxy point (xyz of `proxy_points`, unit `proxy_normals`).
std::vector<Correspondence> correspondences(const TransferSurface& surface, std::span<const glm::vec4> proxy_points,
                                            std::span<const glm::vec4> proxy_normals, double max_distance_m,
                                            double min_normal_cos);

// The closest point over every triangle of the surface (no grid, no radius): its triangle and distance.
Correspondence brute_force_closest(const TransferSurface& surface, const glm::dvec3& p);

// The expression displacements at the correspondences, rotated by `rotation`: [j · P + p] for
// expression j, zero where the correspondence is not in the transfer region.
std::vector<glm::dvec3> deltas(const face::FaceModel& model, const TransferSurface& surface,
                               std::span<const Correspondence> correspondences, const glm::dmat3& rotation);

}  // namespace headon::transfer::reference
