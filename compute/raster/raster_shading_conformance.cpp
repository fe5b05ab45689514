// raster.colour.textured (raster_conformance.h): the textured, SH-lit colour target against the
// CPU reference (raster_reference.h, shade_textured) on the conformance scene's two meshes.
#include <array>
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "common/raster_interface.h"
#include "compute/common/gpu_run.h"
#include "compute/raster/raster_conformance.h"
#include "compute/raster/sh_lighting.h"
#include "compute/raster/synthetic_mesh.h"
#include "compute/raster/texture.h"
#include "engine/util/pixel_packing.h"

namespace headon::raster {

using conformance::Check;

namespace {

// Smooth, full-range patterns (different per channel), so filtering errors would show and
// neighbouring texels differ by a few levels, as in the studio's textures.
Image<glm::u8vec4> pattern(int w, int h, double px, double py) {
    Image<glm::u8vec4> image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double a = std::sin(2 * M_PI * x / px), b = std::cos(2 * M_PI * y / py);
            image.at(x, y) = glm::u8vec4(uint8_t(std::lround(127.5 + 120 * a * b)),
                                         uint8_t(std::lround(127.5 + 120 * std::sin(2 * M_PI * (x + y) / (px + py)))),
                                         uint8_t(std::lround(40 + 200 * double(y) / (h - 1))), 255);
        }
    return image;
}

// A key light from the upper left front and a dimmer fill (Ramamoorthi–Hanrahan convolution of
// two directional lights), so every coefficient is non-zero.
std::array<glm::dvec3, 9> lighting() {
    std::array<glm::dvec3, 9> c{};
    add_directional_light(c, {-0.4, -0.6, -0.7}, {0.75, 0.7, 0.65});
    add_directional_light(c, {0.8, 0.1, -0.5}, {0.2, 0.25, 0.3});
    c[0] += glm::dvec3(0.5, 0.5, 0.55);  // ambient
    return c;
}

std::vector<glm::vec2> planar_uvs(const SyntheticMesh& mesh, float half_w, float half_h) {
    std::vector<glm::vec2> uvs;
    for (const auto& p : mesh.positions) uvs.emplace_back(p.x / (2 * half_w) + 0.5f, p.y / (2 * half_h) + 0.5f);
    return uvs;
}

}  // namespace

Check check_raster_shading(gpu::Context& context, graph::TransientPool& pool) {
    Check check{"raster.colour.textured"};
    check.tolerance = 3.0 / 255.0;
    check.unit = "rgb (0-1)";
    const Intrinsics k{525.0, 525.0, 319.7, 241.3, 640, 480};
    const SyntheticMesh sphere = make_uv_sphere(0.12f, 48, 96), grid = make_grid(0.5f, 0.4f, 20, 20);
    std::vector<glm::vec4> sphere_normals;
    for (const auto& p : sphere.positions) sphere_normals.push_back(glm::vec4(glm::normalize(glm::vec3(p)), 0.0f));
    const std::vector<glm::vec2> sphere_uvs = planar_uvs(sphere, 0.12f, 0.12f), grid_uvs = planar_uvs(grid, 0.25f, 0.2f);
    const Image<glm::u8vec4> sphere_texture = pattern(128, 96, 37, 23), grid_texture = pattern(64, 64, 11, 17);
    const glm::dmat4 sphere_pose = glm::translate(glm::dmat4(1.0), glm::dvec3(0.02, -0.01, 0.7)) *
                                   glm::rotate(glm::dmat4(1.0), 0.3, glm::normalize(glm::dvec3(1, 1, 0)));
    const glm::dmat4 grid_pose = glm::translate(glm::dmat4(1.0), glm::dvec3(-0.05, 0.03, 0.9)) *
                                 glm::rotate(glm::dmat4(1.0), 0.5, glm::dvec3(0, 1, 0));
    const std::array<glm::dvec3, 9> sh = lighting();
    shader::ShLighting sh_gpu{};
    for (size_t b = 0; b < 9; ++b) sh_gpu.coefficients[b] = glm::vec4(glm::vec3(sh[b]), 0.0f);

    auto sphere_tex = Texture::create(context, sphere_texture, "raster.conformance.sphere_texture");
    auto grid_tex = Texture::create(context, grid_texture, "raster.conformance.grid_texture");
    if (!sphere_tex || !grid_tex) {
        check.detail = (sphere_tex ? grid_tex.error() : sphere_tex.error()).reason;
        return check;
    }
    RasterReadback gpu;
    auto ok = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
        MeshRasterInput meshes[2] = {
            {.positions = gpu_run::upload(graph, "raster.sphere.positions", sphere.positions),
             .triangles = gpu_run::upload(graph, "raster.sphere.triangles", sphere.triangles),
             .triangle_count = sphere.triangle_count(),
             .camera_from_model = glm::mat4(sphere_pose),
             .normals = gpu_run::upload(graph, "raster.sphere.normals", sphere_normals),
             .uvs = gpu_run::upload(graph, "raster.sphere.uvs", sphere_uvs),
             .albedo = sphere_tex->import(graph)},
            {.positions = gpu_run::upload(graph, "raster.grid.positions", grid.positions),
             .triangles = gpu_run::upload(graph, "raster.grid.triangles", grid.triangles),
             .triangle_count = grid.triangle_count(),
             .camera_from_model = glm::mat4(grid_pose),
             .triangle_offset = sphere.triangle_count(),
             .uvs = gpu_run::upload(graph, "raster.grid.uvs", grid_uvs),
             .albedo = grid_tex->import(graph)},
        };
        const RasterView view{.intrinsics = k, .lighting = graph.upload_new_buffer("raster.lighting", &sh_gpu, sizeof(sh_gpu))};
        read_back(graph, add_mesh_raster(graph, view, meshes), gpu);
    });
    if (!ok) {
        check.detail = ok.error().reason;
        return check;
    }

    auto ref = reference::RaycastImage::empty(k);
    auto cast = [&](const SyntheticMesh& mesh, const glm::dmat4& pose, uint32_t offset, const std::vector<glm::vec4>& normals) {
        std::vector<glm::dvec3> positions, vertex_normals;
        std::vector<glm::uvec3> triangles;
        for (const auto& p : mesh.positions) positions.emplace_back(p);
        for (const auto& n : normals) vertex_normals.emplace_back(n);
        for (const auto& t : mesh.triangles) triangles.emplace_back(t);
        reference::raycast_mesh(ref, k, positions, triangles, pose, 0.05, offset, vertex_normals);
    };
    cast(sphere, sphere_pose, 0, sphere_normals);
    cast(grid, grid_pose, sphere.triangle_count(), {});
    std::vector<glm::dvec2> uvs_sphere(sphere_uvs.begin(), sphere_uvs.end()), uvs_grid(grid_uvs.begin(), grid_uvs.end());

    conformance::ErrorStats error;
    size_t compared = 0;
    const int w = k.width, h = k.height;
    for (int j = 1; j + 1 < h; ++j)
        for (int i = 1; i + 1 < w; ++i) {
            const size_t px = size_t(j) * w + i;
            const uint32_t id = ref.triangle[px];
            if (id == ~0u || gpu.triangle[px] != id) continue;
            bool interior = true;  // away from triangle edges, where sub-pixel snapping may swap triangles
            for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di) interior = interior && ref.triangle[size_t(j + dj) * w + i + di] == id;
            if (!interior) continue;
            const bool on_sphere = id < sphere.triangle_count();
            const glm::uvec4 t = on_sphere ? sphere.triangles[id] : grid.triangles[id - sphere.triangle_count()];
            const glm::dvec3 expected = reference::shade_textured(on_sphere ? sphere_texture : grid_texture,
                                                                  on_sphere ? uvs_sphere : uvs_grid, glm::uvec3(t),
                                                                  ref.barycentric[px], ref.normal[px], sh);
            const uint32_t c = gpu.colour[px];
            const glm::dvec3 got = unpack_rgb_unit(c);
            const glm::dvec3 d = glm::abs(got - expected);
            error.add(std::max(d.x, std::max(d.y, d.z)));
            ++compared;
        }
    char detail[160];
    std::snprintf(detail, sizeof(detail), "%zu interior pixels (same triangle as the ray cast); 8-bit output", compared);
    return error.check(check.name, check.tolerance, check.unit, detail);
}

}  // namespace headon::raster
