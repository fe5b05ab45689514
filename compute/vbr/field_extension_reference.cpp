#include "compute/vbr/field_extension_reference.h"

#include <algorithm>
#include <cassert>

namespace headon::vbr::reference {

namespace {

// w·v, or 0 where w = 0 (an unknown pixel's value may be anything, NaN included).
glm::dvec3 weighted(const glm::dvec4& p) { return p.w > 0.0 ? p.w * glm::dvec3(p) : glm::dvec3(0.0); }

FieldLevel pull(const FieldLevel& fine, glm::uvec2 size) {
    FieldLevel coarse{size.x, size.y, fine.layers, std::vector<glm::dvec4>(size_t(size.x) * size.y * fine.layers)};
    for (uint32_t k = 0; k < fine.layers; ++k)
        for (uint32_t y = 0; y < size.y; ++y)
            for (uint32_t x = 0; x < size.x; ++x) {
                glm::dvec3 sum(0.0);
                double weight = 0.0;
                for (uint32_t j = 0; j < 2; ++j)
                    for (uint32_t i = 0; i < 2; ++i) {
                        const uint32_t fx = 2 * x + i, fy = 2 * y + j;
                        if (fx >= fine.width || fy >= fine.height) continue;
                        const glm::dvec4& child = fine.at(k, fx, fy);
                        sum += weighted(child);
                        weight += child.w;
                    }
                coarse.values[(size_t(k) * size.y + y) * size.x + x] =
                    weight > 0.0 ? glm::dvec4(sum / weight, std::min(1.0, weight)) : glm::dvec4(0.0);
            }
    return coarse;
}

// Bilinear sample of `coarse` at fine pixel (x, y)'s centre, edge pixels repeated.
glm::dvec4 up(const FieldLevel& coarse, uint32_t layer, uint32_t x, uint32_t y) {
    auto axis = [](uint32_t fine, uint32_t coarse_size, uint32_t& i0, uint32_t& i1, double& f) {
        const int lower = (int(fine) - 1) >> 1;  // floor(fine/2 − 1/4)
        f = (fine & 1u) ? 0.25 : 0.75;
        i0 = uint32_t(std::clamp(lower, 0, int(coarse_size) - 1));
        i1 = uint32_t(std::clamp(lower + 1, 0, int(coarse_size) - 1));
    };
    uint32_t x0, x1, y0, y1;
    double fx, fy;
    axis(x, coarse.width, x0, x1, fx);
    axis(y, coarse.height, y0, y1, fy);
    const glm::dvec4 top = (1.0 - fx) * coarse.at(layer, x0, y0) + fx * coarse.at(layer, x1, y0);
    const glm::dvec4 bottom = (1.0 - fx) * coarse.at(layer, x0, y1) + fx * coarse.at(layer, x1, y1);
    return (1.0 - fy) * top + fy * bottom;
}

FieldLevel push(const FieldLevel& pulled, const FieldLevel& filled_coarser) {
    FieldLevel filled{pulled.width, pulled.height, pulled.layers, std::vector<glm::dvec4>(pulled.values.size())};
    for (uint32_t k = 0; k < pulled.layers; ++k)
        for (uint32_t y = 0; y < pulled.height; ++y)
            for (uint32_t x = 0; x < pulled.width; ++x) {
                const glm::dvec4& own = pulled.at(k, x, y);
                const glm::dvec4 coarse = up(filled_coarser, k, x, y);
                filled.values[(size_t(k) * pulled.height + y) * pulled.width + x] =
                    glm::dvec4(weighted(own) + (1.0 - own.w) * glm::dvec3(coarse), coarse.w);
            }
    return filled;
}

}  // namespace

std::vector<FieldLevel> pull_levels(const std::vector<glm::dvec4>& field, const FieldExtent& extent) {
    assert(check_field(extent, field.size()).ok());
    const std::vector<glm::uvec2> sizes = field_levels(extent);
    std::vector<FieldLevel> levels;
    levels.push_back({extent.width, extent.height, extent.layers, field});
    for (glm::dvec4& p : levels[0].values) p.w = std::clamp(p.w, 0.0, 1.0);
    for (size_t l = 1; l < sizes.size(); ++l) levels.push_back(pull(levels.back(), sizes[l]));
    return levels;
}

std::vector<glm::dvec4> extend_field(const std::vector<glm::dvec4>& field, const FieldExtent& extent) {
    const std::vector<FieldLevel> pulled = pull_levels(field, extent);
    // F_L: the coarsest pulled level, made fully confident where anything was known.
    FieldLevel filled = pulled.back();
    for (glm::dvec4& p : filled.values) p = p.w > 0.0 ? glm::dvec4(glm::dvec3(p), 1.0) : glm::dvec4(0.0);
    if (pulled.size() == 1) return push(pulled[0], filled).values;  // a 1 × 1 field: F_0 from P_0 and itself
    for (size_t l = pulled.size() - 1; l-- > 0;) filled = push(pulled[l], filled);
    return filled.values;
}

}  // namespace headon::vbr::reference
