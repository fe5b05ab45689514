#include "compute/poisson/poisson_window.h"

#include <algorithm>

namespace headon::poisson {

std::optional<PoissonWindow> region_window(const Image<float>& mask, uint32_t border) {
    int x0 = mask.width, y0 = mask.height, x1 = -1, y1 = -1;
    for (int y = 0; y < mask.height; ++y)
        for (int x = 0; x < mask.width; ++x)
            if (mask.at(x, y) > 0.0f) {
                x0 = std::min(x0, x), x1 = std::max(x1, x);
                y0 = std::min(y0, y), y1 = std::max(y1, y);
            }
    if (x1 < 0) return std::nullopt;
    const int b = int(border);
    x0 = std::max(0, x0 - b), y0 = std::max(0, y0 - b);
    x1 = std::min(mask.width - 1, x1 + b), y1 = std::min(mask.height - 1, y1 + b);
    return PoissonWindow{uint32_t(x0), uint32_t(y0), uint32_t(x1 - x0 + 1), uint32_t(y1 - y0 + 1)};
}

Result<void> check_window(uint32_t frame_width, uint32_t frame_height, const PoissonWindow& w) {
    const std::string frame = std::to_string(frame_width) + "×" + std::to_string(frame_height);
    if (frame_width == 0 || frame_height == 0) return make_error("poisson: empty frame " + frame);
    if (size_t(frame_width) * frame_height > size_t(UINT32_MAX))
        return make_error("poisson: a " + frame + " frame is too large for 32-bit indices");
    if (w.width == 0 || w.height == 0 || size_t(w.x) + w.width > frame_width || size_t(w.y) + w.height > frame_height)
        return make_error("poisson: window " + std::to_string(w.width) + "×" + std::to_string(w.height) + " at (" +
                          std::to_string(w.x) + ", " + std::to_string(w.y) + ") does not lie in the " + frame + " frame");
    return {};
}

std::vector<glm::uvec2> poisson_levels(glm::uvec2 window, uint32_t max_levels) {
    std::vector<glm::uvec2> sizes{window};
    while (max_levels == 0 || sizes.size() < max_levels) {
        const glm::uvec2 next = (sizes.back() + 1u) / 2u;
        if (next.x < 2 || next.y < 2 || next == sizes.back()) break;
        sizes.push_back(next);
    }
    return sizes;
}

}  // namespace headon::poisson
