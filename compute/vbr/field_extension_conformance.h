#pragma once
// Conformance of the push–pull field extension (field_extension.h: vbr.extend.pull.l* and
// vbr.extend.push.l*) against field_extension_reference.h:
//   vbr.extend.blobs  a seeded 640×480 field of 3 layers shaped like the renderer's (one per body
//                     part: a head, a neck and a body ellipse cut by the bottom edge) holding smooth
//                     warp-like displacements in pixels, w feathered to 0 over the outer 12 % of
//                     each ellipse, garbage where w = 0;
//   vbr.extend.odd    37×23 with 2 layers: a dozen scattered pixels (corners and edges included, w
//                     partly below 1) in one layer, nothing known in the other; NaN where w = 0.
// Both compare every component (w included) of the float GPU result with the double reference:
// max |Δ| in the field's units. Tolerance 2^-16 · max(1, max |known value|) (256 float ulps of the
// largest value): each output is a chain of convex combinations, ~16 rounded operations per level,
// each off by at most an ulp of the largest value, over ≤ 11 levels. Measured on lavapipe: about
// 2.6e-7 of the largest value (seeds 1–5).
#include <algorithm>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "compute/common/conformance.h"
#include "compute/vbr/field_extension.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"

namespace headon::vbr {

// A known-where-covered field as the renderer makes one: `extent.layers` ellipses (head, neck, body,
// then repeating), values v(p) from `value` at pixel centres, w = 1 inside, feathered to 0 over
// the outer `feather` of the ellipse's normalised radius; `unknown` in xyz where w = 0.
struct Blob {
    glm::dvec2 centre{0.0}, axes{1.0};
    double angle = 0.0;
    double radius(glm::dvec2 p) const;  // normalised: 1 on the ellipse
};
std::vector<Blob> make_part_blobs(uint32_t seed, const FieldExtent& extent);

// A smooth warp-like displacement (pixels): a small rotation about the blob's centre, a
// translation and a gentle wave, all seeded.
struct WarpLike {
    glm::dvec2 centre{0.0}, translation{0.0};
    double angle = 0.0, wave = 0.0, wavelength = 100.0;
    glm::dvec3 operator()(glm::dvec2 p) const;
};
WarpLike make_warp_like(uint32_t seed, uint32_t layer, const Blob& blob);

template <class Value>
std::vector<glm::vec4> make_blob_field(const FieldExtent& extent, const std::vector<Blob>& blobs, Value value,
                                       double feather = 0.12, float unknown = -1.0e3f) {
    std::vector<glm::vec4> field(extent.values());
    for (uint32_t k = 0; k < extent.layers; ++k)
        for (uint32_t y = 0; y < extent.height; ++y)
            for (uint32_t x = 0; x < extent.width; ++x) {
                const glm::dvec2 p(x + 0.5, y + 0.5);
                const double r = blobs[k].radius(p);
                const double t = std::clamp((1.0 - r) / feather, 0.0, 1.0);
                const double w = t * t * (3.0 - 2.0 * t);  // smoothstep
                field[(size_t(k) * extent.height + y) * extent.width + x] =
                    w > 0.0 ? glm::vec4(glm::vec3(value(k, p)), float(w)) : glm::vec4(glm::vec3(unknown), 0.0f);
            }
    return field;
}

// Runs add_field_extension once on `field` and reads the result back.
Result<std::vector<glm::vec4>> run_field_extension(gpu::Context& context, graph::TransientPool& pool,
                                                   const std::vector<glm::vec4>& field, const FieldExtent& extent);

std::vector<conformance::Check> check_field_extension(gpu::Context& context, graph::TransientPool& pool,
                                                      uint32_t seed = 1);

}  // namespace headon::vbr
