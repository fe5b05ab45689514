// The Poisson passes in a compile-only frame graph (no GPU): every dispatch's bindings agree with
// its shader (compile() checks them against the reflected SPIR-V), the schedule unrolls into the
// passes schedule_cost() counts, and a paste into the caller's frame keeps them all alive.
#include <algorithm>

#include <gtest/gtest.h>

#include "compute/poisson/poisson_passes.h"

using namespace headon;
using namespace headon::poisson;

namespace {

size_t count_prefix(const std::vector<std::string>& names, const std::string& prefix) {
    return size_t(std::count_if(names.begin(), names.end(), [&](const std::string& n) { return n.rfind(prefix, 0) == 0; }));
}

}  // namespace

TEST(PoissonGraph, TheScheduleUnrollsIntoCheckedPassesThatAPasteKeepsAlive) {
    for (bool warm : {false, true}) {
        graph::FrameGraph graph(nullptr, nullptr);
        PoissonInputs in{.frame_width = 640, .frame_height = 480, .window = {288, 318, 64, 44}};
        in.destination = graph.import_virtual_buffer("frame", 640 * 480 * 4);
        in.source = graph.import_virtual_buffer("source", 640 * 480 * 4);
        in.mask = graph.import_virtual_buffer("mask", 640 * 480 * 4);
        if (warm) in.warm = graph.import_virtual_buffer("warm", 640 * 480 * 16);
        const PoissonParams params{};
        const PoissonSolve solve = add_poisson_solve(graph, in, params);
        add_poisson_paste(graph, in.destination, solve, in);
        auto ok = graph.compile();
        ASSERT_TRUE(ok.ok()) << ok.error().reason;
        const auto live = graph.live_pass_names();
        const ScheduleCost cost = schedule_cost({64, 44}, params);
        // 64×44 32×22 16×11 8×6 4×3 2×2: per cycle 3 levels × (8 sweeps + restrict + prolong), 2 small
        // levels × (pre + post in one pass each + restrict + prolong), the coarsest in one; + setup, words.
        EXPECT_EQ(cost.passes, 7u * (3 * 10 + 2 * 4 + 1) + 2);
        EXPECT_EQ(count_prefix(live, "poisson."), cost.passes + 1 + (warm ? 1 : 0));  // + paste (+ keep)
        EXPECT_EQ(count_prefix(live, "poisson.shared_sweeps."), 5u * params.cycles);
        EXPECT_EQ(count_prefix(live, "poisson.sweep."), 3u * 8u * params.cycles);
        EXPECT_EQ(count_prefix(live, "poisson.keep"), warm ? 1u : 0u);
        EXPECT_TRUE(graph.culled_pass_names().empty());
    }
}

TEST(PoissonGraph, PlainJacobiIsOneLevelOfSweeps) {
    graph::FrameGraph graph(nullptr, nullptr);
    PoissonInputs in{.frame_width = 100, .frame_height = 80, .window = {10, 10, 30, 20}};
    in.destination = graph.import_virtual_buffer("frame", 100 * 80 * 4);
    in.source = graph.import_virtual_buffer("source", 100 * 80 * 4);
    in.mask = graph.import_virtual_buffer("mask", 100 * 80 * 4);
    // One level of 30×20 = 600 pixels: too many for one workgroup, so the sweeps stay passes.
    const PoissonParams params{.max_levels = 1, .cycles = 2, .coarsest_sweeps = 5};
    add_poisson_paste(graph, in.destination, add_poisson_solve(graph, in, params), in);
    ASSERT_TRUE(graph.compile().ok());
    const auto live = graph.live_pass_names();
    EXPECT_EQ(count_prefix(live, "poisson.sweep.l0."), 10u);
    EXPECT_EQ(count_prefix(live, "poisson.restrict."), 0u);
    EXPECT_EQ(schedule_cost({30, 20}, params).passes, 12u);
}
