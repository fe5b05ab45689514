#pragma once
// Video-based rendering on the CPU, in double: the specification of glsl/vbr/cross_project.comp,
// composite.comp and baseline.comp (vbr_passes.h) and their conformance reference. Images are
// row-major packed RGBA8 words (R in the low byte); fields part_count layers of dvec4.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "compute/vbr/vbr_passes.h"
#include "engine/util/camera.h"

namespace headon::vbr::reference {

// The raster pass's output, read back: triangle id (HEADON_RASTER_EMPTY_TRIANGLE where empty) and
// the barycentric weights of corners b and c, per pixel.
struct Coverage {
    ImageSize size;
    std::vector<uint32_t> triangle_id;
    std::vector<glm::vec2> barycentric;
};

struct Proxy {
    std::vector<glm::uvec3> triangles;
    std::vector<glm::dvec3> rest, weights, masks;  // per vertex
    std::vector<uint32_t> colours;                 // packed RGBA8 per vertex (baseline)
};

std::vector<glm::dvec4> cross_project(const Coverage& coverage, const Proxy& proxy,
                                      const std::array<glm::dmat4, 9>& keyframe_from_rest, const Intrinsics& camera);

// RGBA in [0, 1] at `position` (pixel units, texel centres at +0.5, clamped to the edge).
glm::dvec4 bilinear(const std::vector<uint32_t>& image, ImageSize size, glm::dvec2 position);

// The composited frame as unrounded RGB in [0, 1] per pixel (the GPU rounds to 8 bits).
std::vector<glm::dvec3> composite(const std::vector<glm::dvec4>& field,
                                  const std::array<const std::vector<uint32_t>*, part_count>& keyframes,
                                  const std::vector<uint32_t>& background, ImageSize size);

std::vector<glm::dvec3> baseline(const Coverage& coverage, const Proxy& proxy, const std::vector<uint32_t>& background);

}  // namespace headon::vbr::reference
