// The Poisson reference (compute/poisson/poisson_reference.h) on cases whose answer is known in
// closed form, so that it cannot share a bug with the shaders it checks: one unknown pixel by hand,
// a constant offset reproduced exactly, a linear ramp (discretely harmonic) filled in exactly, a
// ramp across a Neumann frame edge, mixed gradients over a flat destination equal to the source's;
// and the reference's own multigrid schedule converging to the exact solution, faster than Jacobi.
#include <cmath>

#include <gtest/gtest.h>

#include "compute/poisson/poisson_passes.h"
#include "compute/poisson/poisson_reference.h"
#include "compute/poisson/poisson_scene.h"

using namespace headon;
using namespace headon::poisson;

namespace {

Image<float> disc_mask(int w, int h, glm::dvec2 centre, double radius) {
    Image<float> mask(w, h, 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (glm::length(glm::dvec2(x + 0.5, y + 0.5) - centre) <= radius) mask.at(x, y) = 1.0f;
    return mask;
}

// Max over unknowns of |u − expected(x, y)| (frame coordinates), all channels.
template <class Expected>
double max_error(const reference::System& s, const std::vector<glm::dvec3>& u, Expected expected) {
    double worst = 0.0;
    for (uint32_t y = 0; y < s.window.height; ++y)
        for (uint32_t x = 0; x < s.window.width; ++x) {
            const size_t i = size_t(y) * s.window.width + x;
            if (s.level0.system[i].w <= 0.0) continue;
            const glm::dvec3 d = u[i] - expected(int(s.window.x + x), int(s.window.y + y));
            worst = std::max({worst, std::abs(d.x), std::abs(d.y), std::abs(d.z)});
        }
    return worst;
}

reference::System build(const Image<glm::u8vec3>& d, const Image<glm::u8vec3>& s, const Image<float>& m,
                        Guidance g, uint32_t border = 2) {
    auto window = region_window(m, border);
    EXPECT_TRUE(window.has_value());
    auto system = reference::build_system(d, s, m, *window, g);
    EXPECT_TRUE(system.ok()) << system.error().reason;
    return std::move(*system);
}

}  // namespace

TEST(PoissonReference, WindowIsTheBoundingBoxGrownByTheBorderAndClamped) {
    Image<float> mask(20, 10, 0.0f);
    EXPECT_FALSE(region_window(mask, 2).has_value());
    mask.at(5, 4) = mask.at(8, 6) = 1.0f;
    EXPECT_EQ(*region_window(mask, 2), (PoissonWindow{3, 2, 8, 7}));
    mask.at(0, 9) = 0.5f;  // touches the left and bottom edges: clamped there
    EXPECT_EQ(*region_window(mask, 2), (PoissonWindow{0, 2, 11, 8}));
    EXPECT_FALSE(check_window(20, 10, {15, 0, 6, 1}).ok());
    EXPECT_TRUE(check_window(20, 10, {14, 0, 6, 10}).ok());
}

TEST(PoissonReference, LevelsHalveWhileBothSidesStayAtLeastTwo) {
    const auto levels = poisson_levels({64, 44}, 0);
    ASSERT_EQ(levels.size(), 6u);  // 64×44 32×22 16×11 8×6 4×3 2×2
    EXPECT_EQ(levels[2], glm::uvec2(16, 11));
    EXPECT_EQ(levels[5], glm::uvec2(2, 2));
    EXPECT_EQ(poisson_levels({64, 44}, 1).size(), 1u);
    EXPECT_EQ(poisson_levels({64, 44}, 3).size(), 3u);
    EXPECT_EQ(poisson_levels({3, 40}, 0).size(), 2u);  // 3×40 2×20, then 1 px wide: stop
}

TEST(PoissonReference, OneUnknownPixelIsTheMeanOfItsBoundaryPlusTheGuidance) {
    // 3×3 frame, the centre unknown. Destination: neighbours 10, 20, 30, 40 (red), centre 0.
    // Source: centre 100, neighbours 90, 95, 105, 110. Source guidance Σ(g_p − g_q) = 400 − 400 = 0 →
    // f = (10+20+30+40)/4 = 25. Mixed: |Δf*| = 10, 20, 30, 40 against |Δg| = 10, 5, 5, 10: the
    // destination's wins for q = 20, 30, 40 (−20, −30, −40) and ties keep the source's (100 − 90).
    Image<glm::u8vec3> d(3, 3, glm::u8vec3(0)), s(3, 3, glm::u8vec3(0));
    Image<float> m(3, 3, 0.0f);
    m.at(1, 1) = 1.0f;
    d.at(0, 1) = glm::u8vec3(10, 0, 0), d.at(2, 1) = glm::u8vec3(20, 0, 0);
    d.at(1, 0) = glm::u8vec3(30, 0, 0), d.at(1, 2) = glm::u8vec3(40, 0, 0);
    s.at(1, 1) = glm::u8vec3(100, 0, 0);
    s.at(0, 1) = glm::u8vec3(90, 0, 0), s.at(2, 1) = glm::u8vec3(95, 0, 0);
    s.at(1, 0) = glm::u8vec3(105, 0, 0), s.at(1, 2) = glm::u8vec3(110, 0, 0);
    const reference::System plain = build(d, s, m, Guidance::source, 1);
    ASSERT_EQ(plain.unknowns, 1u);
    auto exact = reference::solve_exact(plain);
    ASSERT_TRUE(exact.ok());
    EXPECT_NEAR((*exact)[4].x, 25.0, 1e-9);
    const reference::System mixed = build(d, s, m, Guidance::mixed, 1);
    EXPECT_DOUBLE_EQ(mixed.level0.system[4].x, 10.0 - 20.0 - 30.0 - 40.0);
    auto mixed_exact = reference::solve_exact(mixed);
    EXPECT_NEAR((*mixed_exact)[4].x, (100.0 - 80.0) / 4.0, 1e-9);
}

TEST(PoissonReference, AConstantOffsetIsReproducedExactly) {
    // Destination = source + 20 everywhere: the source's gradients with the destination's boundary
    // give source + 20 inside, texture and all; mixed gradients are the same pairs.
    const BlendScene scene = make_blend_scene({.width = 96, .height = 72, .centre = {48, 36}, .radii = {20, 14}});
    Image<glm::u8vec3> d = scene.source, s = scene.source;
    for (auto& p : s.pixels) p = glm::u8vec3(glm::min(glm::ivec3(p), glm::ivec3(200)));
    for (size_t i = 0; i < d.pixels.size(); ++i) d.pixels[i] = s.pixels[i] + glm::u8vec3(20);
    for (Guidance g : {Guidance::source, Guidance::mixed}) {
        const reference::System sys = build(d, s, scene.mask, g);
        auto exact = reference::solve_exact(sys);
        ASSERT_TRUE(exact.ok());
        EXPECT_LT(max_error(sys, *exact, [&](int x, int y) { return glm::dvec3(s.at(x, y)) + 20.0; }), 1e-8);
        EXPECT_LT(reference::max_residual(sys, *exact), 1e-9);
    }
}

TEST(PoissonReference, ALinearRampIsFilledInExactly) {
    // Destination a ramp (red x + y + 10, green 2y), source flat: the guidance is 0, the solution the discrete
    // harmonic function with the ramp on the boundary — the ramp itself.
    const int w = 80, h = 60;
    Image<glm::u8vec3> d(w, h), s(w, h, glm::u8vec3(77));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) d.at(x, y) = glm::u8vec3(uint8_t(x + y + 10), uint8_t(2 * y), uint8_t(100));
    const Image<float> m = disc_mask(w, h, {40, 30}, 20);
    const reference::System sys = build(d, s, m, Guidance::source);
    auto exact = reference::solve_exact(sys);
    ASSERT_TRUE(exact.ok());
    EXPECT_LT(max_error(sys, *exact, [&](int x, int y) { return glm::dvec3(d.at(x, y)); }), 1e-8);
}

TEST(PoissonReference, ARampAcrossTheFrameEdgeKeepsItsNeumannSide) {
    // A region cut by the frame's left edge, the destination a ramp in y only: its derivative across
    // that edge is 0, so it also solves the Neumann condition there (3·f_p − f_right − f_up − f_down = 0).
    const int w = 40, h = 50;
    Image<glm::u8vec3> d(w, h), s(w, h, glm::u8vec3(5));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) d.at(x, y) = glm::u8vec3(uint8_t(3 * y + 20));
    const Image<float> m = disc_mask(w, h, {2, 25}, 14);
    const reference::System sys = build(d, s, m, Guidance::source);
    EXPECT_EQ(sys.window.x, 0u);
    auto exact = reference::solve_exact(sys);
    ASSERT_TRUE(exact.ok());
    EXPECT_LT(max_error(sys, *exact, [&](int x, int y) { return glm::dvec3(d.at(x, y)); }), 1e-8);
}

TEST(PoissonReference, MixedOverAFlatDestinationIsTheSourceGuidance) {
    BlendScene scene = make_blend_scene({.width = 96, .height = 72, .centre = {48, 36}, .radii = {20, 14}});
    for (auto& p : scene.destination.pixels) p = glm::u8vec3(120, 90, 80);
    const reference::System mixed = build(scene.destination, scene.source, scene.mask, Guidance::mixed);
    const reference::System plain = build(scene.destination, scene.source, scene.mask, Guidance::source);
    ASSERT_EQ(mixed.level0.system.size(), plain.level0.system.size());
    for (size_t i = 0; i < mixed.level0.system.size(); ++i) EXPECT_EQ(mixed.level0.system[i], plain.level0.system[i]);
}

TEST(PoissonReference, ByMaskCopiesBetweenFullPixelsAndMixesElsewhere) {
    BlendScene scene = make_blend_scene({.width = 96, .height = 72, .centre = {48, 36}, .radii = {20, 14}});
    auto system = [&](Guidance g) { return build(scene.destination, scene.source, scene.mask, g).level0.system; };
    // Mask 0.5 everywhere inside: a band throughout, so every pair mixes.
    for (auto& m : scene.mask.pixels) m = m > 0.0f ? 0.5f : 0.0f;
    EXPECT_EQ(system(Guidance::by_mask), system(Guidance::mixed));  // a band everywhere: mixed
    // A copied core with a band: core pairs equal the source's, band pairs the mixed ones.
    scene = make_blend_scene({.width = 96, .height = 72, .centre = {48, 36}, .radii = {20, 14}, .transition = 0.3});
    const auto by_mask = system(Guidance::by_mask), source = system(Guidance::source), mixed = system(Guidance::mixed);
    const auto window = *region_window(scene.mask, 2);
    size_t core = 0, band = 0, differs = 0;
    for (uint32_t y = 1; y + 1 < window.height; ++y)
        for (uint32_t x = 1; x + 1 < window.width; ++x) {
            const int fx = int(window.x + x), fy = int(window.y + y);
            const size_t i = size_t(y) * window.width + x;
            bool all_full = scene.mask.at(fx, fy) >= 1.0f, none_full = scene.mask.at(fx, fy) < 1.0f;
            for (const glm::ivec2 o : {glm::ivec2(-1, 0), glm::ivec2(1, 0), glm::ivec2(0, -1), glm::ivec2(0, 1)}) {
                all_full = all_full && scene.mask.at(fx + o.x, fy + o.y) >= 1.0f;
                none_full = none_full && scene.mask.at(fx + o.x, fy + o.y) < 1.0f;
            }
            if (all_full) core += 1, differs += by_mask[i] != source[i];
            if (none_full && scene.mask.at(fx, fy) > 0.0f) band += 1, differs += by_mask[i] != mixed[i];
        }
    EXPECT_GT(core, 300u);
    EXPECT_GT(band, 100u);
    EXPECT_EQ(differs, 0u);
    EXPECT_NE(source, mixed);  // the scene tells the two apart
}

TEST(PoissonReference, TheMultigridScheduleConvergesToTheExactSolutionFasterThanJacobi) {
    const BlendScene scene = make_blend_scene({});
    const reference::System sys = build(scene.destination, scene.source, scene.mask, Guidance::mixed);
    auto exact = reference::solve_exact(sys);
    ASSERT_TRUE(exact.ok());
    PoissonParams many{.cycles = 16};
    const auto multigrid = reference::run_schedule(sys, sys.level0.u, many);
    EXPECT_LT(reference::max_residual(sys, multigrid), 1e-6);
    EXPECT_LT(max_error(sys, multigrid, [&](int x, int y) {
                  const size_t i = size_t(y - sys.window.y) * sys.window.width + size_t(x - sys.window.x);
                  return (*exact)[i];
              }),
              1e-5);
    // Plain Jacobi with as many level-0 sweeps as 4 default cycles do, far from converged.
    const PoissonParams defaults{};
    const auto cost = schedule_cost({sys.window.width, sys.window.height}, defaults);
    const PoissonParams jacobi{.max_levels = 1, .cycles = 1, .coarsest_sweeps = cost.level0_sweeps};
    const double jacobi_residual = reference::max_residual(sys, reference::run_schedule(sys, sys.level0.u, jacobi));
    const double multigrid_residual = reference::max_residual(sys, reference::run_schedule(sys, sys.level0.u, defaults));
    EXPECT_LT(multigrid_residual, 0.01);
    EXPECT_GT(jacobi_residual, 10.0 * multigrid_residual);
}

TEST(PoissonReference, MismatchedImagesAreRefusedWithTheirSizes) {
    Image<glm::u8vec3> d(10, 10), s(10, 9);
    Image<float> m(10, 10, 1.0f);
    auto r = reference::build_system(d, s, m, {0, 0, 10, 10}, Guidance::mixed);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().reason.find("10×9"), std::string::npos) << r.error().reason;
}
