#pragma once
// CPU reference of the mesh raster pass: ray casting in double precision. Pixel (i, j) casts the
// ray through ((i + 0.5 − cx)/fx, (j + 0.5 − cy)/fy, 1) (engine convention) and keeps the nearest
// hit with Z ≥ near. Brute force over each triangle's projected bounding box: it runs once per
// test, so clarity beats speed. Triangles with a corner nearer than `near` are skipped (the
// reference is for meshes in front of the camera; the GPU clips them instead).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

#include "engine/util/camera.h"
#include "engine/util/image.h"

namespace headon::raster::reference {

struct RaycastImage {
    int width = 0, height = 0;
    std::vector<double> depth;         // camera z in metres, 0 where no hit
    std::vector<uint32_t> triangle;    // triangle_offset + index, ~0u where no hit
    std::vector<glm::dvec2> barycentric;  // weights of corners b and c
    std::vector<glm::dvec3> normal;    // unit normal, camera space (as the raster pass's target)

    static RaycastImage empty(const Intrinsics& k);
};

// Ray-casts one mesh into `image` (nearest hit wins, so several calls compose several meshes).
void raycast_mesh(RaycastImage& image, const Intrinsics& k, std::span<const glm::dvec3> positions,
                  std::span<const glm::uvec3> triangles, const glm::dmat4& camera_from_model, double near_m,
                  uint32_t triangle_offset = 0, std::span<const glm::dvec3> vertex_normals = {});
// vertex_normals (model space, optional): the normal is their barycentric interpolation, rotated
// and normalised; without them, the face normal by winding.

// The textured colour target (raster_passes.h: albedo(uv) ⊙ SH irradiance(n), clamped to [0, 1]).
// Sampling as Vulkan's linear filter at level 0 with clamp to edge: texel (x, y) has its centre at
// ((x + 0.5)/W, (y + 0.5)/H); the four texels around uv·(W, H) − 0.5 are blended bilinearly.
glm::dvec4 sample_bilinear(const Image<glm::u8vec4>& texture, glm::dvec2 uv);
// Σ_b coefficients[b] · Y_b(n), the 9 real SH basis functions in the order of
// glsl/common/raster_interface.h (ShLighting).
glm::dvec3 sh_irradiance(const std::array<glm::dvec3, 9>& coefficients, const glm::dvec3& n);
// The colour of a ray-cast hit: triangle `tri` (vertex indices), barycentrics (b1, b2) of corners
// b and c, the hit's unit normal (RaycastImage::normal).
glm::dvec3 shade_textured(const Image<glm::u8vec4>& texture, std::span<const glm::dvec2> uvs, const glm::uvec3& tri,
                          const glm::dvec2& barycentric, const glm::dvec3& normal,
                          const std::array<glm::dvec3, 9>& lighting);

}  // namespace headon::raster::reference
