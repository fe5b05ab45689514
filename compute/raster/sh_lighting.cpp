#include "compute/raster/sh_lighting.h"

#include <numbers>

#include <glm/geometric.hpp>

namespace headon::raster {

std::array<double, 9> sh_basis(const glm::dvec3& n) {
    return {0.282095,
            0.488603 * n.y,
            0.488603 * n.z,
            0.488603 * n.x,
            1.092548 * n.x * n.y,
            1.092548 * n.y * n.z,
            0.315392 * (3 * n.z * n.z - 1),
            1.092548 * n.x * n.z,
            0.546274 * (n.x * n.x - n.y * n.y)};
}

void add_directional_light(ShCoefficients& sh, glm::dvec3 direction, glm::dvec3 colour) {
    constexpr double pi = std::numbers::pi;
    constexpr double band[9] = {pi, 2 * pi / 3, 2 * pi / 3, 2 * pi / 3, pi / 4, pi / 4, pi / 4, pi / 4, pi / 4};
    const std::array<double, 9> y = sh_basis(glm::normalize(direction));
    for (size_t b = 0; b < 9; ++b) sh[b] += colour * (band[b] * y[b]);
}

}  // namespace headon::raster
