#pragma once
// The rectangle of the frame a Poisson solve works on: the region's bounding box plus a border of
// fixed destination pixels, clamped to the frame. All GPU work of a solve is proportional to it.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::poisson {

struct PoissonWindow {
    uint32_t x = 0, y = 0, width = 0, height = 0;  // frame pixels
    size_t pixels() const { return size_t(width) * size_t(height); }
    bool operator==(const PoissonWindow&) const = default;
};

// The bounding box of the mask's pixels > 0, grown by `border` (clamped to the frame); nothing
// when no pixel is > 0.
std::optional<PoissonWindow> region_window(const Image<float>& mask, uint32_t border);

// A non-empty window inside a frame of at least 1×1 whose pixel count fits 32-bit shader indices.
Result<void> check_window(uint32_t frame_width, uint32_t frame_height, const PoissonWindow& window);

// Window sizes of levels 0 … L: level l+1 is ceil(W_l/2) × ceil(H_l/2), added while it is at least
// 2 px on both sides and fewer than max_levels (0: no limit) levels exist.
std::vector<glm::uvec2> poisson_levels(glm::uvec2 window, uint32_t max_levels);

}  // namespace headon::poisson
