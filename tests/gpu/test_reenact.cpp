// The reenactment's own kernels on the GPU (lavapipe in CI, validation on): the mouth warp against
// its CPU reference for three seeds (what `headon conformance` runs for seed 1), and a warp whose
// answer is known without the reference: a source fan that is the target's shifted by (7, 3)
// pixels reads back the source image shifted by the same amount.
#include <cstdio>

#include "compute/common/gpu_run.h"
#include "compute/reenact/mouth_warp.h"
#include "compute/reenact/reenact_conformance.h"
#include "conformance_checks.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;

class Reenact : public headon::test::GpuTest {};

TEST_F(Reenact, MouthWarpConformsToTheCpuReference) {
    graph::TransientPool pool(gpu_context());
    for (uint32_t seed : {1u, 2u, 3u}) {
        const auto checks = reenact::check_reenact_kernels(gpu_context(), pool, seed);
        headon::test::expect_all_pass(checks, 1);
        for (const auto& c : checks) std::printf("seed %u %s: max %.3g %s %s\n", seed, c.name.c_str(), c.max_err, c.unit.c_str(), c.detail.c_str());
    }
}

TEST_F(Reenact, MouthWarpOfAShiftedFanIsTheShiftedSource) {
    const int w = 96, h = 64;
    std::vector<uint32_t> source(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) source[size_t(y) * w + x] = uint32_t(x * 2) | uint32_t(y * 3) << 8 | 77u << 16 | 255u << 24;
    reenact::LipPolygon target{{{30, 30}, {38, 24}, {48, 23}, {58, 24}, {66, 30}, {58, 37}, {48, 38}, {38, 37}}};
    reenact::LipPolygon from = target;
    for (auto& p : from) p += glm::dvec2(7, 3);
    const auto push = reenact::mouth_warp_geometry(target, from, w, h, w, h);
    ASSERT_TRUE(push.has_value());
    graph::TransientPool pool(gpu_context());
    std::vector<uint32_t> warped;
    auto ran = gpu_run::run_once(gpu_context(), pool, [&](graph::FrameGraph& graph) {
        gpu_run::read_into(graph, "warped", reenact::add_mouth_warp(graph, gpu_run::upload(graph, "source", source), *push).warped, warped);
    });
    ASSERT_TRUE(ran) << ran.error().reason;
    ASSERT_EQ(warped.size(), source.size());
    size_t inside = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const uint32_t got = warped[size_t(y) * w + x];
            if ((got >> 24) == 0) continue;
            ++inside;
            EXPECT_EQ(got, source[size_t(y + 3) * w + size_t(x + 7)]) << "pixel " << x << ", " << y;
        }
    // The enlarged fan (×1.25 of a 36 × 15 px mouth) covers a few hundred pixels.
    EXPECT_GT(inside, 300u);
    EXPECT_EQ(warped[0] >> 24, 0u);
}
