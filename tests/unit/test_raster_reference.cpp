// The raster stage's CPU references (compute/raster/raster_reference.h), which conformance uses as
// oracles for the GPU raster and shading passes, against closed forms on the CPU: ray casting planes
// with known depth, normal, triangle and barycentrics; second-order SH irradiance of a constant and
// of a directional light against the cosine lobe's SH series; bilinear sampling of a linear ramp
// and of a checkerboard. A bug here would otherwise be shared by the GPU and its check.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "compute/raster/raster_reference.h"

using namespace headon;
using namespace headon::raster;

namespace {

Intrinsics small_camera() { return {.fx = 100, .fy = 100, .cx = 40, .cy = 30, .width = 80, .height = 60}; }

glm::dvec3 pixel_direction(const Intrinsics& k, int i, int j) {
    return {(i + 0.5 - k.cx) / k.fx, (j + 0.5 - k.cy) / k.fy, 1.0};  // z = 1: the ray parameter is camera z
}

// A square in the model's z = z0 plane, corners (±h, ±h), as triangles (0,1,2) and (0,2,3): the
// first holds the corner (h, −h), the second (−h, h); both wind towards +z.
struct Square {
    std::vector<glm::dvec3> positions;
    std::vector<glm::uvec3> triangles{{0, 1, 2}, {0, 2, 3}};
};
Square square(double h, double z0) {
    return {{{-h, -h, z0}, {h, -h, z0}, {h, h, z0}, {-h, h, z0}}};
}

glm::dmat4 rotation_about_x(double angle_rad) {
    glm::dmat4 r(1.0);
    r[1][1] = r[2][2] = std::cos(angle_rad);
    r[1][2] = std::sin(angle_rad);
    r[2][1] = -std::sin(angle_rad);
    return r;
}

Image<glm::u8vec4> texture_of(int w, int h, auto texel) {
    Image<glm::u8vec4> t(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) t.at(x, y) = texel(x, y);
    return t;
}

}  // namespace

TEST(RasterReference, FrontoParallelPlaneHasItsDepthNormalTriangleAndBarycentrics) {
    const Intrinsics k = small_camera();
    const double z0 = 2.0;
    const Square s = square(10.0, z0);  // covers the whole view
    auto image = reference::RaycastImage::empty(k);
    reference::raycast_mesh(image, k, s.positions, s.triangles, glm::dmat4(1.0), 0.1, 100);
    int compared = 0;
    for (int j = 0; j < k.height; ++j)
        for (int i = 0; i < k.width; ++i) {
            const size_t px = size_t(j) * size_t(k.width) + size_t(i);
            const glm::dvec3 hit = pixel_direction(k, i, j) * z0;
            ASSERT_NEAR(image.depth[px], z0, 1e-12) << i << "," << j;
            EXPECT_NEAR(glm::length(image.normal[px] - glm::dvec3(0, 0, 1)), 0.0, 1e-12);
            if (std::abs(hit.x - hit.y) < 1e-9) continue;  // on the shared diagonal either triangle is right
            // Corner weights of a point (x, y) of the square: triangle 0 spans (−h,−h) → (h,−h) → (h,h),
            // so (x, y) = p0 + b1·(2h, 0) + b2·(2h, 2h); triangle 1 spans (−h,−h) → (h,h) → (−h,h).
            const double h = 10.0;
            const bool first = hit.x > hit.y;
            EXPECT_EQ(image.triangle[px], first ? 100u : 101u);
            const glm::dvec2 expected = first ? glm::dvec2((hit.x - hit.y) / (2 * h), (hit.y + h) / (2 * h))
                                              : glm::dvec2((hit.x + h) / (2 * h), (hit.y - hit.x) / (2 * h));
            EXPECT_NEAR(image.barycentric[px].x, expected.x, 1e-12);
            EXPECT_NEAR(image.barycentric[px].y, expected.y, 1e-12);
            ++compared;
        }
    EXPECT_GT(compared, k.width * k.height * 9 / 10);
}

TEST(RasterReference, TiltedPlaneDepthIsTheRayPlaneIntersection) {
    // The model's z = 0 square turned 30° about x and moved 3 m ahead: the plane n·X = n·t with
    // n = R·ẑ, so the ray (u, v, 1) meets it at camera z = (n·t)/(n·d).
    const Intrinsics k = small_camera();
    const double angle = 30.0 * M_PI / 180.0;
    glm::dmat4 camera_from_model = rotation_about_x(angle);
    camera_from_model[3] = glm::dvec4(0.0, 0.0, 3.0, 1.0);
    const glm::dvec3 n = glm::dmat3(camera_from_model) * glm::dvec3(0, 0, 1), t(0.0, 0.0, 3.0);
    const Square s = square(4.0, 0.0);  // its corners stay 1 to 5 m ahead, and it fills the view
    auto image = reference::RaycastImage::empty(k);
    reference::raycast_mesh(image, k, s.positions, s.triangles, camera_from_model, 0.1);
    for (int j = 0; j < k.height; ++j)
        for (int i = 0; i < k.width; ++i) {
            const size_t px = size_t(j) * size_t(k.width) + size_t(i);
            const glm::dvec3 d = pixel_direction(k, i, j);
            ASSERT_NEAR(image.depth[px], glm::dot(n, t) / glm::dot(n, d), 1e-12) << i << "," << j;
            EXPECT_NEAR(glm::length(image.normal[px] - n), 0.0, 1e-12);
            EXPECT_LT(image.triangle[px], 2u);
        }
}

TEST(RasterReference, CoversThePixelsWhoseCentresTheTriangleContains) {
    // A square whose image spans columns [20, 40) and rows [10, 30) exactly (z = 1, fx = fy = 100):
    // the pixels with centres i + 0.5 inside, 20 × 20 of them, and no others.
    const Intrinsics k = small_camera();
    const double z0 = 1.0;
    const double x0 = (20 - k.cx) / k.fx, x1 = (40 - k.cx) / k.fx, y0 = (10 - k.cy) / k.fy, y1 = (30 - k.cy) / k.fy;
    const std::vector<glm::dvec3> positions{{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0}};
    const std::vector<glm::uvec3> triangles{{0, 1, 2}, {0, 2, 3}};
    auto image = reference::RaycastImage::empty(k);
    reference::raycast_mesh(image, k, positions, triangles, glm::dmat4(1.0), 0.1);
    for (int j = 0; j < k.height; ++j)
        for (int i = 0; i < k.width; ++i) {
            const size_t px = size_t(j) * size_t(k.width) + size_t(i);
            const bool inside = i >= 20 && i < 40 && j >= 10 && j < 30;
            EXPECT_EQ(image.depth[px] > 0, inside) << i << "," << j;
            EXPECT_EQ(image.triangle[px] != ~0u, inside) << i << "," << j;
        }
}

TEST(RasterReference, NearestSurfaceWinsAcrossCalls) {
    // A far wall, then a small near square over its centre cast in a second call with another
    // triangle offset (as several meshes compose): the near one where it covers, the wall elsewhere;
    // the same result when the near one is cast first.
    const Intrinsics k = small_camera();
    const Square wall = square(10.0, 3.0), card = square(0.2, 1.0);  // card: ±20 px about the centre
    for (bool card_first : {false, true}) {
        auto image = reference::RaycastImage::empty(k);
        auto cast_wall = [&] { reference::raycast_mesh(image, k, wall.positions, wall.triangles, glm::dmat4(1.0), 0.1, 0); };
        auto cast_card = [&] { reference::raycast_mesh(image, k, card.positions, card.triangles, glm::dmat4(1.0), 0.1, 10); };
        if (card_first) cast_card(), cast_wall();
        else cast_wall(), cast_card();
        for (int j = 0; j < k.height; ++j)
            for (int i = 0; i < k.width; ++i) {
                const size_t px = size_t(j) * size_t(k.width) + size_t(i);
                const bool on_card = std::abs(i + 0.5 - k.cx) < 20 && std::abs(j + 0.5 - k.cy) < 20;
                EXPECT_NEAR(image.depth[px], on_card ? 1.0 : 3.0, 1e-12) << i << "," << j;
                EXPECT_EQ(image.triangle[px] >= 10, on_card) << i << "," << j;
            }
    }
}

TEST(RasterReference, SkipsTrianglesNearerThanNear) {
    const Intrinsics k = small_camera();
    const Square s = square(10.0, 0.05);
    auto image = reference::RaycastImage::empty(k);
    reference::raycast_mesh(image, k, s.positions, s.triangles, glm::dmat4(1.0), 0.1);
    for (size_t px = 0; px < image.depth.size(); ++px) {
        EXPECT_EQ(image.depth[px], 0.0);
        EXPECT_EQ(image.triangle[px], ~0u);
    }
}

TEST(RasterReference, VertexNormalsAreInterpolatedByBarycentrics) {
    // Corner normals along x, y and z: the normal at weights (b1, b2) is normalize(1 − b1 − b2, b1, b2),
    // then turned by camera_from_model's rotation.
    const Intrinsics k = small_camera();
    const glm::dmat4 camera_from_model = rotation_about_x(10.0 * M_PI / 180.0);
    const std::vector<glm::dvec3> positions{{-1, -1, 2}, {1, -1, 2}, {1, 1, 2}};
    const std::vector<glm::uvec3> triangles{{0, 1, 2}};
    const std::vector<glm::dvec3> normals{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    auto image = reference::RaycastImage::empty(k);
    reference::raycast_mesh(image, k, positions, triangles, camera_from_model, 0.1, 0, normals);
    int compared = 0;
    for (size_t px = 0; px < image.depth.size(); ++px) {
        if (image.triangle[px] == ~0u) continue;
        const glm::dvec2 b = image.barycentric[px];
        const glm::dvec3 expected = glm::dmat3(camera_from_model) * glm::normalize(glm::dvec3(1 - b.x - b.y, b.x, b.y));
        EXPECT_NEAR(glm::length(image.normal[px] - expected), 0.0, 1e-12);
        ++compared;
    }
    EXPECT_GT(compared, k.width * k.height / 4);
}

// The real SH basis in closed form (order Y00, Y1−1, Y10, Y11, Y2−2, Y2−1, Y20, Y21, Y22).
std::array<double, 9> sh_basis(const glm::dvec3& n) {
    const double k0 = 0.5 / std::sqrt(M_PI), k1 = std::sqrt(3.0 / (4.0 * M_PI)), k2 = 0.5 * std::sqrt(15.0 / M_PI);
    const double k20 = 0.25 * std::sqrt(5.0 / M_PI), k22 = 0.25 * std::sqrt(15.0 / M_PI);
    return {k0,           k1 * n.y,     k1 * n.z, k1 * n.x, k2 * n.x * n.y, k2 * n.y * n.z, k20 * (3 * n.z * n.z - 1),
            k2 * n.x * n.z, k22 * (n.x * n.x - n.y * n.y)};
}

std::vector<glm::dvec3> sphere_directions() {
    std::vector<glm::dvec3> out;
    for (int a = 0; a < 12; ++a)
        for (int b = 0; b <= 6; ++b) {
            const double theta = M_PI * b / 6, phi = 2 * M_PI * a / 12 + 0.1;
            out.push_back({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
        }
    return out;
}

// The basis constants are printed to 6 significant digits in the reference and the shader.
constexpr double k_sh_tol = 2e-6;

TEST(RasterReference, ShIrradianceOfAConstantIsConstant) {
    std::array<glm::dvec3, 9> c{};
    c[0] = glm::dvec3(1.0, 0.5, 2.0) * (2.0 * std::sqrt(M_PI));  // Y00 = 1/(2√π): irradiance (1, 0.5, 2)
    for (const glm::dvec3& n : sphere_directions()) {
        const glm::dvec3 e = reference::sh_irradiance(c, n);
        EXPECT_NEAR(e.r, 1.0, k_sh_tol);
        EXPECT_NEAR(e.g, 0.5, k_sh_tol);
        EXPECT_NEAR(e.b, 2.0, k_sh_tol);
    }
}

TEST(RasterReference, ShIrradianceOfADirectionalLightIsTheCosineLobeSeries) {
    // A unit directional light from l convolved with the clamped cosine: coefficients Â_l·Y_lm(l)
    // with Â = (π, 2π/3, π/4) (Ramamoorthi & Hanrahan 2001). By the addition theorem the irradiance
    // at n depends on cos θ = n·l alone: Σ_l Â_l (2l+1)/(4π) P_l(cos θ) = 1/4 + cos θ/2 + 5/32 (3cos²θ − 1),
    // the first three terms of max(0, cos θ)'s Legendre series.
    const std::array<double, 9> a_hat{M_PI, 2 * M_PI / 3, 2 * M_PI / 3, 2 * M_PI / 3, M_PI / 4,
                                      M_PI / 4, M_PI / 4, M_PI / 4, M_PI / 4};
    for (const glm::dvec3 l : {glm::dvec3(0, 0, 1), glm::normalize(glm::dvec3(0.3, -0.5, 0.8)),
                               glm::normalize(glm::dvec3(-1, 0.2, 0.1))}) {
        const std::array<double, 9> y = sh_basis(l);
        std::array<glm::dvec3, 9> c{};
        for (size_t b = 0; b < 9; ++b) c[b] = glm::dvec3(a_hat[b] * y[b]);
        for (const glm::dvec3& n : sphere_directions()) {
            const double cos_theta = glm::dot(n, l);
            const double expected = 0.25 + 0.5 * cos_theta + 5.0 / 32.0 * (3 * cos_theta * cos_theta - 1);
            EXPECT_NEAR(reference::sh_irradiance(c, n).g, expected, k_sh_tol) << "cos θ " << cos_theta;
        }
        // Facing the light and edge-on: the truncated series' known values 17/16 and 3/32.
        EXPECT_NEAR(reference::sh_irradiance(c, l).r, 17.0 / 16.0, k_sh_tol);
        const glm::dvec3 side = glm::normalize(glm::cross(l, glm::dvec3(0.6, 0.7, 0.2)));
        EXPECT_NEAR(reference::sh_irradiance(c, side).r, 3.0 / 32.0, k_sh_tol);
    }
}

TEST(RasterReference, BilinearSamplingOfALinearRampIsExact) {
    // Texel (x, y) = (15x, 12y, 3x + 5y, 255): linear, so between texel centres the blend is the
    // ramp at uv·(W, H) − 0.5, and outside them clamp to edge holds the border texel's value.
    const int w = 16, h = 8;
    const auto ramp = texture_of(w, h, [](int x, int y) { return glm::u8vec4(15 * x, 12 * y, 3 * x + 5 * y, 255); });
    auto expected = [&](double sx, double sy) {
        sx = std::clamp(sx, 0.0, double(w - 1));
        sy = std::clamp(sy, 0.0, double(h - 1));
        return glm::dvec4(15 * sx, 12 * sy, 3 * sx + 5 * sy, 255) / 255.0;
    };
    for (double u = -0.1; u <= 1.1; u += 0.0123)
        for (double v = -0.1; v <= 1.1; v += 0.0371) {
            const glm::dvec4 got = reference::sample_bilinear(ramp, {u, v});
            const glm::dvec4 want = expected(u * w - 0.5, v * h - 0.5);
            for (int c = 0; c < 4; ++c) ASSERT_NEAR(got[c], want[c], 1e-12) << "uv " << u << "," << v << " channel " << c;
        }
}

TEST(RasterReference, BilinearSamplingOfACheckerboard) {
    // At texel centres the texel itself; midway between four texels (a texel corner) their mean.
    const int w = 8, h = 6;
    const auto board = texture_of(w, h, [](int x, int y) {
        return (x + y) % 2 ? glm::u8vec4(255, 0, 40, 255) : glm::u8vec4(0, 255, 200, 0);
    });
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::dvec4 got = reference::sample_bilinear(board, {(x + 0.5) / w, (y + 0.5) / h});
            const glm::dvec4 want = glm::dvec4(board.at(x, y)) / 255.0;
            for (int c = 0; c < 4; ++c) EXPECT_NEAR(got[c], want[c], 1e-12) << x << "," << y;
        }
    for (int y = 1; y < h; ++y)
        for (int x = 1; x < w; ++x) {
            const glm::dvec4 got = reference::sample_bilinear(board, {double(x) / w, double(y) / h});
            const glm::dvec4 want = (glm::dvec4(255, 0, 40, 255) + glm::dvec4(0, 255, 200, 0)) / 2.0 / 255.0;
            for (int c = 0; c < 4; ++c) EXPECT_NEAR(got[c], want[c], 1e-12) << "corner " << x << "," << y;
        }
}
