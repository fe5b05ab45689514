#pragma once
// Conformance of the eye warp (eye_warp.h) against its CPU reference, on seeded procedural input
// (needs no data):
//   reenact.eye_warp   two noisy 128 × 45 class textures on a head-fixed crop plane, 4 random head
//                      poses (±0.3 rad, 0.45–0.75 m) seen by a 320 × 240 camera, lid polygons on
//                      the plane projected (one scene with closed lids: the minimum opening), a
//                      blend weight of 0.37 between the classes: max |Δ channel| (8-bit levels)
//                      over the window pixels both sides call inside the crop, and the mask.
//                      Tolerance 1 level: the float homography puts a crop place ~1e-4 crop pixels
//                      from the double one, which moves a value across a rounding boundary by at
//                      most one level. A pixel inside the crop or of another mask value on one side
//                      only (a ray exactly on an edge) may be at most 0.5 % of the window's inside
//                      pixels; more counts as an error of 255.
#include <vector>

#include "compute/common/conformance.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"

namespace headon::reenact {

std::vector<conformance::Check> check_eye_warp(gpu::Context& context, graph::TransientPool& pool, uint32_t seed = 1);

}  // namespace headon::reenact
