#include "compute/raster/raster_reference.h"

#include <algorithm>
#include <cmath>

#include "compute/raster/sh_lighting.h"

namespace headon::raster::reference {

RaycastImage RaycastImage::empty(const Intrinsics& k) {
    RaycastImage image;
    image.width = k.width;
    image.height = k.height;
    const size_t n = size_t(k.width) * size_t(k.height);
    image.depth.assign(n, 0.0);
    image.triangle.assign(n, ~0u);
    image.barycentric.assign(n, glm::dvec2(0.0));
    image.normal.assign(n, glm::dvec3(0.0));
    return image;
}

void raycast_mesh(RaycastImage& image, const Intrinsics& k, std::span<const glm::dvec3> positions,
                  std::span<const glm::uvec3> triangles, const glm::dmat4& camera_from_model, double near_m,
                  uint32_t triangle_offset, std::span<const glm::dvec3> vertex_normals) {
    const glm::dmat3 rotation(camera_from_model);
    for (size_t t = 0; t < triangles.size(); ++t) {
        const glm::uvec3 tri = triangles[t];
        glm::dvec3 p[3];
        for (int c = 0; c < 3; ++c) p[c] = glm::dvec3(camera_from_model * glm::dvec4(positions[tri[c]], 1.0));
        if (p[0].z < near_m || p[1].z < near_m || p[2].z < near_m) continue;
        double u_min = INFINITY, u_max = -INFINITY, v_min = INFINITY, v_max = -INFINITY;
        for (const auto& q : p) {
            const double u = k.fx * q.x / q.z + k.cx, v = k.fy * q.y / q.z + k.cy;
            u_min = std::min(u_min, u), u_max = std::max(u_max, u);
            v_min = std::min(v_min, v), v_max = std::max(v_max, v);
        }
        // Pixels whose centre i + 0.5 lies in [min, max].
        const int i0 = std::max(0, int(std::ceil(u_min - 0.5))), i1 = std::min(k.width - 1, int(std::floor(u_max - 0.5)));
        const int j0 = std::max(0, int(std::ceil(v_min - 0.5))), j1 = std::min(k.height - 1, int(std::floor(v_max - 0.5)));
        const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
        const glm::dvec3 n = glm::cross(e1, e2);
        const double n_len = glm::length(n);
        for (int j = j0; j <= j1; ++j) {
            for (int i = i0; i <= i1; ++i) {
                // Möller–Trumbore with the ray from the origin along d.
                const glm::dvec3 d((i + 0.5 - k.cx) / k.fx, (j + 0.5 - k.cy) / k.fy, 1.0);
                const glm::dvec3 h = glm::cross(d, e2);
                const double det = glm::dot(e1, h);
                if (std::abs(det) < 1e-300) continue;
                const glm::dvec3 s = -p[0];
                const double b1 = glm::dot(s, h) / det;
                const glm::dvec3 q = glm::cross(s, e1);
                const double b2 = glm::dot(d, q) / det;
                if (b1 < 0 || b2 < 0 || b1 + b2 > 1) continue;
                const double z = glm::dot(e2, q) / det;  // ray parameter; d.z = 1, so also camera z
                if (z < near_m) continue;
                const size_t px = size_t(j) * size_t(image.width) + size_t(i);
                if (image.depth[px] != 0.0 && image.depth[px] <= z) continue;
                image.depth[px] = z;
                image.triangle[px] = triangle_offset + uint32_t(t);
                image.barycentric[px] = {b1, b2};
                image.normal[px] = n_len > 0 ? n / n_len : glm::dvec3(0.0);
                if (!vertex_normals.empty()) {
                    const glm::dvec3 m = rotation * ((1 - b1 - b2) * vertex_normals[tri.x] + b1 * vertex_normals[tri.y] +
                                                     b2 * vertex_normals[tri.z]);
                    if (glm::length(m) > 0) image.normal[px] = glm::normalize(m);
                }
            }
        }
    }
}

glm::dvec4 sample_bilinear(const Image<glm::u8vec4>& texture, glm::dvec2 uv) {
    const double x = uv.x * texture.width - 0.5, y = uv.y * texture.height - 0.5;
    const double x0 = std::floor(x), y0 = std::floor(y);
    const double fx = x - x0, fy = y - y0;
    auto texel = [&](double tx, double ty) {
        const int cx = std::clamp(int(tx), 0, texture.width - 1), cy = std::clamp(int(ty), 0, texture.height - 1);
        return glm::dvec4(texture.at(cx, cy)) / 255.0;
    };
    return (1 - fy) * ((1 - fx) * texel(x0, y0) + fx * texel(x0 + 1, y0)) +
           fy * ((1 - fx) * texel(x0, y0 + 1) + fx * texel(x0 + 1, y0 + 1));
}

glm::dvec3 sh_irradiance(const std::array<glm::dvec3, 9>& c, const glm::dvec3& n) {
    const std::array<double, 9> y = sh_basis(n);
    glm::dvec3 e(0);
    for (size_t b = 0; b < 9; ++b) e += c[b] * y[b];
    return e;
}

glm::dvec3 shade_textured(const Image<glm::u8vec4>& texture, std::span<const glm::dvec2> uvs, const glm::uvec3& tri,
                          const glm::dvec2& barycentric, const glm::dvec3& normal,
                          const std::array<glm::dvec3, 9>& lighting) {
    const glm::dvec2 uv = (1 - barycentric.x - barycentric.y) * uvs[tri.x] + barycentric.x * uvs[tri.y] +
                          barycentric.y * uvs[tri.z];
    const glm::dvec3 albedo(sample_bilinear(texture, uv));
    return glm::clamp(albedo * sh_irradiance(lighting, normal), 0.0, 1.0);
}

}  // namespace headon::raster::reference
