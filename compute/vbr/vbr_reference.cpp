#include "compute/vbr/vbr_reference.h"

#include <algorithm>
#include <cmath>

#include "common/raster_interface.h"

namespace headon::vbr::reference {

namespace {

glm::dvec4 unpack(uint32_t word) {
    return glm::dvec4(word & 0xFFu, (word >> 8) & 0xFFu, (word >> 16) & 0xFFu, (word >> 24) & 0xFFu) / 255.0;
}

template <class T>
T interpolate(const std::vector<T>& values, const glm::uvec3& t, glm::dvec2 b) {
    return (1.0 - b.x - b.y) * values[t.x] + b.x * values[t.y] + b.y * values[t.z];
}

}  // namespace

std::vector<glm::dvec4> cross_project(const Coverage& coverage, const Proxy& proxy,
                                      const std::array<glm::dmat4, 9>& keyframe_from_rest, const Intrinsics& camera) {
    const size_t plane = coverage.size.pixels();
    std::vector<glm::dvec4> field(part_count * plane, glm::dvec4(0.0));
    for (uint32_t y = 0; y < coverage.size.height; ++y)
        for (uint32_t x = 0; x < coverage.size.width; ++x) {
            const size_t pixel = size_t(y) * coverage.size.width + x;
            const uint32_t id = coverage.triangle_id[pixel];
            if (id == HEADON_RASTER_EMPTY_TRIANGLE) continue;
            const glm::uvec3 t = proxy.triangles[id];
            const glm::dvec2 b(coverage.barycentric[pixel]);
            const glm::dvec4 point(interpolate(proxy.rest, t, b), 1.0);
            const glm::dvec3 s = interpolate(proxy.weights, t, b), m = interpolate(proxy.masks, t, b);
            for (uint32_t p = 0; p < part_count; ++p) {
                const glm::dvec3 q = s.x * glm::dvec3(keyframe_from_rest[3 * p] * point) +
                                     s.y * glm::dvec3(keyframe_from_rest[3 * p + 1] * point) +
                                     s.z * glm::dvec3(keyframe_from_rest[3 * p + 2] * point);
                if (q.z <= 0.0) continue;
                const glm::dvec2 source(camera.fx * q.x / q.z + camera.cx, camera.fy * q.y / q.z + camera.cy);
                const glm::dvec2 centre(x + 0.5, y + 0.5);
                field[p * plane + pixel] = glm::dvec4(source - centre, m[p], 1.0);
            }
        }
    return field;
}

glm::dvec4 bilinear(const std::vector<uint32_t>& image, ImageSize size, glm::dvec2 position) {
    const glm::dvec2 t = position - 0.5;
    const glm::dvec2 base = glm::floor(t), f = t - base;
    auto at = [&](double x, double y) {
        const int xi = std::clamp(int(x), 0, int(size.width) - 1), yi = std::clamp(int(y), 0, int(size.height) - 1);
        return unpack(image[size_t(yi) * size.width + size_t(xi)]);
    };
    return (1 - f.x) * (1 - f.y) * at(base.x, base.y) + f.x * (1 - f.y) * at(base.x + 1, base.y) +
           (1 - f.x) * f.y * at(base.x, base.y + 1) + f.x * f.y * at(base.x + 1, base.y + 1);
}

std::vector<glm::dvec3> composite(const std::vector<glm::dvec4>& field,
                                  const std::array<const std::vector<uint32_t>*, part_count>& keyframes,
                                  const std::vector<uint32_t>& background, ImageSize size) {
    const size_t plane = size.pixels();
    std::vector<glm::dvec3> out(plane);
    for (uint32_t y = 0; y < size.height; ++y)
        for (uint32_t x = 0; x < size.width; ++x) {
            const size_t pixel = size_t(y) * size.width + x;
            std::array<double, part_count> m{};
            double total = 0;
            for (uint32_t p = 0; p < part_count; ++p) total += m[p] = std::max(field[p * plane + pixel].z, 0.0);
            for (double& v : m) v = total > 1e-6 ? v / total : 1.0 / part_count;
            glm::dvec3 colour(0.0);
            double coverage = 0;
            for (uint32_t p = 0; p < part_count; ++p) {
                const glm::dvec2 d(field[p * plane + pixel]);
                const glm::dvec4 s = bilinear(*keyframes[p], size, glm::dvec2(x + 0.5, y + 0.5) + d);
                colour += m[p] * s.a * glm::dvec3(s);
                coverage += m[p] * s.a;
            }
            colour += (1.0 - coverage) * glm::dvec3(unpack(background[pixel]));
            out[pixel] = glm::clamp(colour, 0.0, 1.0);
        }
    return out;
}

std::vector<glm::dvec3> baseline(const Coverage& coverage, const Proxy& proxy, const std::vector<uint32_t>& background) {
    std::vector<glm::dvec3> out(coverage.size.pixels());
    for (size_t pixel = 0; pixel < out.size(); ++pixel) {
        const uint32_t id = coverage.triangle_id[pixel];
        if (id == HEADON_RASTER_EMPTY_TRIANGLE) {
            out[pixel] = glm::dvec3(unpack(background[pixel]));
            continue;
        }
        const glm::uvec3 t = proxy.triangles[id];
        const glm::dvec2 b(coverage.barycentric[pixel]);
        out[pixel] = glm::clamp((1.0 - b.x - b.y) * glm::dvec3(unpack(proxy.colours[t.x])) + b.x * glm::dvec3(unpack(proxy.colours[t.y])) +
                                    b.y * glm::dvec3(unpack(proxy.colours[t.z])),
                                0.0, 1.0);
    }
    return out;
}

}  // namespace headon::vbr::reference
