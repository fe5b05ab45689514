// The Poisson blend on the GPU (lavapipe in CI), validation on: the conformance checks `headon
// conformance` prints (seeds 1 and 2), and on the GPU's output: a constant offset reproduced to
// within a level, the frame outside the region untouched, the in-place paste into a caller's frame,
// the warm start beating a cold one at the same schedule, an empty mask, and bad input refused.
#include <cmath>
#include <cstdio>

#include "compute/common/gpu_run.h"
#include "compute/poisson/poisson_blender.h"
#include "compute/poisson/poisson_conformance.h"
#include "compute/poisson/poisson_passes.h"
#include "compute/poisson/poisson_reference.h"
#include "compute/poisson/poisson_scene.h"
#include "engine/util/pixel_packing.h"
#include "gpu_test_context.h"

using namespace headon;
using namespace headon::poisson;
using headon::test::gpu_context;

namespace {

class Poisson : public headon::test::GpuTest {};

std::unique_ptr<PoissonBlender> make_blender(const PoissonParams& params = {}, bool warm = true) {
    auto blender = PoissonBlender::create(gpu_context(), params, warm);
    EXPECT_TRUE(blender.ok()) << blender.error().reason;
    return std::move(*blender);
}

double residual_of(const BlendScene& scene, const BlendResult& r, Guidance g) {
    auto sys = reference::build_system(scene.destination, scene.source, scene.mask, *r.window, g);
    EXPECT_TRUE(sys.ok());
    return reference::max_residual(*sys, std::vector<glm::dvec3>(r.solution.begin(), r.solution.end()));
}

}  // namespace

TEST_F(Poisson, BlendConformsToTheCpuReference) {
    graph::TransientPool pool(gpu_context());
    for (uint32_t seed : {1u, 2u}) {
        const auto checks = check_poisson_kernels(gpu_context(), pool, seed);
        ASSERT_EQ(checks.size(), 11u);
        for (const auto& c : checks) {
            EXPECT_TRUE(c.passed) << c.name << ": max " << c.max_err << " rms " << c.rms_err << " tol " << c.tolerance
                                  << " " << c.detail;
            std::printf("seed %u %s: max %.3g %s (tolerance %.3g) %s\n", seed, c.name.c_str(), c.max_err,
                        c.unit.c_str(), c.tolerance, c.detail.c_str());
        }
    }
}

TEST_F(Poisson, AConstantOffsetComesOutWithinALevelAndNothingElseChanges) {
    graph::TransientPool pool(gpu_context());
    const BlendScene scene = make_blend_scene({});
    Image<glm::u8vec3> source = scene.source, destination = scene.source;
    for (auto& p : source.pixels) p = glm::u8vec3(glm::min(glm::ivec3(p), glm::ivec3(200)));
    for (size_t i = 0; i < source.pixels.size(); ++i) destination.pixels[i] = source.pixels[i] + glm::u8vec3(40);
    // Beyond the region and its boundary ring (whose source the guidance reads) the source is anything.
    auto near_region = [&](int x, int y) {
        for (const glm::ivec2 o : {glm::ivec2(0), glm::ivec2(-1, 0), glm::ivec2(1, 0), glm::ivec2(0, -1), glm::ivec2(0, 1)})
            if (scene.mask.contains(x + o.x, y + o.y) && scene.mask.at(x + o.x, y + o.y) > 0.0f) return true;
        return false;
    };
    for (int y = 0; y < source.height; ++y)
        for (int x = 0; x < source.width; ++x)
            if (!near_region(x, y)) source.at(x, y) = glm::u8vec3(uint8_t(x * 7 + y), uint8_t(y * 13), 0);
    auto blender = make_blender({.guidance = Guidance::source});
    auto out = blender->blend_detailed(pool, destination, source, scene.mask);
    ASSERT_TRUE(out.ok()) << out.error().reason;
    int worst_inside = 0;
    size_t changed_outside = 0;
    for (int y = 0; y < destination.height; ++y)
        for (int x = 0; x < destination.width; ++x) {
            const glm::ivec3 d = glm::ivec3(out->image.at(x, y)) - glm::ivec3(destination.at(x, y));
            if (scene.mask.at(x, y) > 0.0f)
                worst_inside = std::max({worst_inside, std::abs(d.x), std::abs(d.y), std::abs(d.z)});
            else
                changed_outside += d != glm::ivec3(0);
        }
    EXPECT_LE(worst_inside, 1);
    EXPECT_EQ(changed_outside, 0u);
    EXPECT_LT(out->window->pixels(), size_t(80 * 60));  // the work is the region's, not the frame's
    size_t shared = 0;  // per cycle: pre and post of the 8×6 and 4×3 levels, the 2×2 coarsest
    for (const auto& p : out->profile.passes) shared += p.name.rfind("poisson.shared_sweeps.", 0) == 0;
    EXPECT_EQ(shared, 5u * PoissonParams{}.cycles);
}

TEST_F(Poisson, PasteWritesOnlyTheRegionIntoTheCallersFrame) {
    graph::TransientPool pool(gpu_context());
    const BlendScene scene = make_blend_scene(eye_scene_spec());
    std::vector<uint32_t> destination, source, pasted, window_words;
    pack_rgba_words(scene.destination, destination);
    pack_rgba_words(scene.source, source);
    for (auto& w : destination) w = (w & 0x00FFFFFFu) | 0x7F000000u;  // an alpha the paste must keep outside
    const PoissonWindow window = *region_window(scene.mask, 2);
    auto ran = gpu_run::run_once(gpu_context(), pool, [&](graph::FrameGraph& graph) {
        PoissonInputs in{.frame_width = 640, .frame_height = 480, .window = window};
        in.destination = gpu_run::upload(graph, "test.destination", destination);
        in.source = gpu_run::upload(graph, "test.source", source);
        in.mask = gpu_run::upload(graph, "test.mask", scene.mask.pixels);
        const PoissonSolve solve = add_poisson_solve(graph, in, {});
        gpu_run::read_into(graph, "test.words", solve.words, window_words);
        gpu_run::read_into(graph, "test.pasted", add_poisson_paste(graph, in.destination, solve, in), pasted);
    });
    ASSERT_TRUE(ran.ok()) << ran.error().reason;
    ASSERT_EQ(pasted.size(), destination.size());
    size_t inside = 0, mismatches = 0;
    for (uint32_t y = 0; y < 480; ++y)
        for (uint32_t x = 0; x < 640; ++x) {
            const size_t p = size_t(y) * 640 + x;
            const bool in_window = x >= window.x && y >= window.y && x < window.x + window.width && y < window.y + window.height;
            if (scene.mask.pixels[p] > 0.0f && in_window) {
                ++inside;
                mismatches += pasted[p] != window_words[(y - window.y) * window.width + (x - window.x)];
            } else {
                mismatches += pasted[p] != destination[p];
            }
        }
    EXPECT_GT(inside, 400u);
    EXPECT_EQ(mismatches, 0u);
}

TEST_F(Poisson, WarmStartConvergesFurtherThanColdWithTheSameSweeps) {
    graph::TransientPool pool(gpu_context());
    const PoissonParams one_cycle{.cycles = 1};
    SceneSpec spec{};
    const BlendScene first = make_blend_scene(spec);
    spec.content_shift = {2.0, 1.0};
    const BlendScene second = make_blend_scene(spec);
    auto warm = make_blender({.cycles = 6});
    ASSERT_TRUE(warm->blend(pool, first.destination, first.source, first.mask).ok());
    warm->set_params(one_cycle);
    auto warm_out = warm->blend_detailed(pool, second.destination, second.source, second.mask);
    ASSERT_TRUE(warm_out.ok());
    EXPECT_TRUE(warm_out->warm);
    auto cold = make_blender(one_cycle, false);
    auto cold_out = cold->blend_detailed(pool, second.destination, second.source, second.mask);
    ASSERT_TRUE(cold_out.ok());
    EXPECT_FALSE(cold_out->warm);
    // A fresh warm-start blender's first call is a cold start, bit for bit (its cleared buffer
    // must match no serial).
    auto fresh = make_blender(one_cycle, true);
    auto fresh_out = fresh->blend_detailed(pool, second.destination, second.source, second.mask);
    ASSERT_TRUE(fresh_out.ok());
    EXPECT_FALSE(fresh_out->warm);
    EXPECT_EQ(fresh_out->solution, cold_out->solution);
    const double r_warm = residual_of(second, *warm_out, Guidance::mixed);
    const double r_cold = residual_of(second, *cold_out, Guidance::mixed);
    std::printf("one V-cycle on the next frame: residual warm %.4g, cold %.4g levels\n", r_warm, r_cold);
    EXPECT_LT(r_warm, 0.5 * r_cold);
    // After reset() the same call starts cold again and gives the cold result.
    warm->reset();
    auto reset_out = warm->blend_detailed(pool, second.destination, second.source, second.mask);
    ASSERT_TRUE(reset_out.ok());
    EXPECT_FALSE(reset_out->warm);
    EXPECT_EQ(reset_out->solution, cold_out->solution);
}

TEST_F(Poisson, EmptyMaskReturnsTheDestinationAndBadInputIsRefused) {
    graph::TransientPool pool(gpu_context());
    const BlendScene scene = make_blend_scene({.width = 64, .height = 48, .centre = {32, 24}, .radii = {8, 6}});
    auto blender = make_blender();
    auto empty = blender->blend(pool, scene.destination, scene.source, Image<float>(64, 48, 0.0f));
    ASSERT_TRUE(empty.ok());
    EXPECT_EQ(empty->pixels, scene.destination.pixels);
    auto wrong = blender->blend(pool, scene.destination, Image<glm::u8vec3>(64, 47), scene.mask);
    ASSERT_FALSE(wrong.ok());
    EXPECT_NE(wrong.error().reason.find("64×47"), std::string::npos) << wrong.error().reason;
    EXPECT_FALSE(PoissonBlender::create(gpu_context(), {.border = 0}).ok());
    EXPECT_FALSE(PoissonBlender::create(gpu_context(), {.omega = 1.5f}).ok());
}
