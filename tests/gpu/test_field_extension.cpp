// The push–pull field extension on the GPU (lavapipe in CI), validation on: the conformance checks
// `headon conformance` prints, and the properties push–pull guarantees (field_extension.h), each on
// the GPU's result: known pixels unchanged, everything a convex combination of known values
// (range, constants), every pixel of a layer with data filled and an empty layer left 0, neighbour
// differences away from the data at most R·2^-k when the first k levels there know nothing, a ramp
// continued at its border but not extrapolated; and the per-pass times at 640×480×3.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "compute/common/gpu_run.h"
#include "compute/vbr/field_extension.h"
#include "compute/vbr/field_extension_conformance.h"
#include "compute/vbr/field_extension_reference.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;

namespace {

class FieldExtension : public headon::test::GpuTest {};

const vbr::FieldExtent kParts{640, 480, 3};

size_t index(const vbr::FieldExtent& e, uint32_t k, uint32_t x, uint32_t y) {
    return (size_t(k) * e.height + y) * e.width + x;
}

std::vector<glm::vec4> warp_field(uint32_t seed, std::vector<vbr::Blob>* blobs_out = nullptr) {
    const std::vector<vbr::Blob> blobs = vbr::make_part_blobs(seed, kParts);
    std::vector<vbr::WarpLike> warps;
    for (uint32_t k = 0; k < kParts.layers; ++k) warps.push_back(vbr::make_warp_like(seed, k, blobs[k]));
    if (blobs_out) *blobs_out = blobs;
    return vbr::make_blob_field(kParts, blobs, [&](uint32_t k, glm::dvec2 p) { return warps[k](p); });
}

std::vector<glm::vec4> extend(const std::vector<glm::vec4>& field, const vbr::FieldExtent& extent) {
    graph::TransientPool pool(gpu_context());
    auto out = vbr::run_field_extension(gpu_context(), pool, field, extent);
    EXPECT_TRUE(out.ok()) << out.error().reason;
    return out ? *out : std::vector<glm::vec4>(field.size(), glm::vec4(NAN));
}

// Per layer and component, the range of the known (w > 0) values.
struct Range {
    glm::dvec3 low{INFINITY}, high{-INFINITY};
};
std::vector<Range> known_ranges(const std::vector<glm::vec4>& field, const vbr::FieldExtent& e) {
    std::vector<Range> ranges(e.layers);
    for (uint32_t k = 0; k < e.layers; ++k)
        for (size_t i = 0; i < e.pixels_per_layer(); ++i) {
            const glm::vec4& p = field[k * e.pixels_per_layer() + i];
            if (p.w <= 0.0f) continue;
            ranges[k].low = glm::min(ranges[k].low, glm::dvec3(p));
            ranges[k].high = glm::max(ranges[k].high, glm::dvec3(p));
        }
    return ranges;
}

}  // namespace

TEST_F(FieldExtension, ConformsToTheCpuReference) {
    graph::TransientPool pool(gpu_context());
    for (uint32_t seed : {1u, 2u, 3u, 4u, 5u}) {
        const auto checks = vbr::check_field_extension(gpu_context(), pool, seed);
        ASSERT_EQ(checks.size(), 2u);
        for (const auto& c : checks) {
            EXPECT_TRUE(c.passed) << c.name << " seed " << seed << ": max " << c.max_err << " rms " << c.rms_err
                                  << " tol " << c.tolerance << " " << c.detail;
            std::printf("seed %u %-18s max %.3g rms %.3g (tolerance %.3g %s) %s\n", seed, c.name.c_str(), c.max_err,
                        c.rms_err, c.tolerance, c.unit.c_str(), c.detail.c_str());
        }
    }
}

TEST_F(FieldExtension, KnownPixelsKeepTheirValuesAndTheRestStaysInTheKnownRange) {
    const std::vector<glm::vec4> field = warp_field(3);
    const std::vector<glm::vec4> out = extend(field, kParts);
    const std::vector<Range> ranges = known_ranges(field, kParts);
    size_t known = 0, changed = 0, not_filled = 0, outside = 0;
    for (uint32_t k = 0; k < kParts.layers; ++k)
        for (size_t i = 0; i < kParts.pixels_per_layer(); ++i) {
            const size_t j = k * kParts.pixels_per_layer() + i;
            if (field[j].w == 1.0f) {
                ++known;
                changed += glm::vec3(out[j]) == glm::vec3(field[j]) ? 0 : 1;  // exactly, not nearly
            }
            not_filled += out[j].w == 1.0f ? 0 : 1;
            // Convex combinations in float: at most a few ulps beyond the range.
            const glm::dvec3 slack = 1e-6 * glm::max(glm::abs(ranges[k].low), glm::abs(ranges[k].high));
            const glm::dvec3 v(out[j]);
            outside += glm::all(glm::greaterThanEqual(v, ranges[k].low - slack)) &&
                               glm::all(glm::lessThanEqual(v, ranges[k].high + slack))
                           ? 0
                           : 1;
        }
    EXPECT_GT(known, 50000u);
    EXPECT_EQ(changed, 0u) << "of " << known << " known pixels";
    EXPECT_EQ(not_filled, 0u) << "pixels with w != 1 after the extension";
    EXPECT_EQ(outside, 0u) << "pixels outside the range of the known values";
}

TEST_F(FieldExtension, AConstantExtendsToThatConstant) {
    const glm::dvec3 c(3.25, -7.5, 0.1);
    const std::vector<glm::vec4> field = vbr::make_blob_field(kParts, vbr::make_part_blobs(4, kParts),
                                                              [&](uint32_t, glm::dvec2) { return c; });
    const std::vector<glm::vec4> out = extend(field, kParts);
    double worst = 0;
    for (const glm::vec4& p : out) worst = std::max(worst, glm::length(glm::dvec3(p) - glm::dvec3(glm::vec3(c))));
    // w·c + (1 − w)·c is c up to float rounding: ≤ 2^-16 of the largest component, as in conformance.
    EXPECT_LE(worst, std::ldexp(7.5, -16));
}

TEST_F(FieldExtension, AnEmptyLayerStaysZeroAndUnknownValuesDoNotLeak) {
    const vbr::FieldExtent e{64, 48, 2};
    std::vector<glm::vec4> field(e.values(), glm::vec4(NAN, INFINITY, NAN, 0.0f));
    field[index(e, 0, 10, 40)] = glm::vec4(1.0f, 2.0f, 3.0f, 1.0f);
    field[index(e, 0, 50, 5)] = glm::vec4(-1.0f, 0.0f, 5.0f, 0.5f);
    const std::vector<glm::vec4> out = extend(field, e);
    size_t bad = 0;
    for (size_t i = 0; i < e.pixels_per_layer(); ++i) {
        bad += std::isfinite(out[i].x + out[i].y + out[i].z) && out[i].w == 1.0f ? 0 : 1;
        bad += out[e.pixels_per_layer() + i] == glm::vec4(0.0f) ? 0 : 1;
    }
    EXPECT_EQ(bad, 0u);
}

// Degenerate and tiny extents (one pixel, one row, one column, odd at every level), each with a
// few known pixels, against the reference: the border and clamping rules where they matter most.
TEST_F(FieldExtension, TinyAndDegenerateSizesMatchTheReference) {
    const vbr::FieldExtent extents[] = {{1, 1, 2}, {1, 5, 1}, {5, 1, 1}, {2, 2, 1}, {3, 3, 2}, {7, 2, 1}, {64, 1, 1}, {9, 17, 1}};
    uint32_t seed = 11;
    for (const vbr::FieldExtent& e : extents) {
        std::vector<glm::vec4> field(e.values(), glm::vec4(NAN, NAN, NAN, 0.0f));
        for (size_t i = 0; i < field.size(); ++i) {
            seed = seed * 1664525u + 1013904223u;  // a fixed LCG: the same pixels every run
            if ((seed >> 28) < 5) field[i] = glm::vec4(float(seed % 97) - 48.0f, float(seed % 13), 1.5f, (seed >> 24) % 2 ? 1.0f : 0.4f);
        }
        field[0] = glm::vec4(3.0f, -2.0f, 1.0f, 0.6f);  // at least one known pixel in layer 0
        const std::vector<glm::vec4> out = extend(field, e);
        const auto expected = vbr::reference::extend_field(std::vector<glm::dvec4>(field.begin(), field.end()), e);
        double worst = 0;
        for (size_t i = 0; i < out.size(); ++i)
            for (int c = 0; c < 4; ++c) worst = std::max(worst, std::isnan(out[i][c]) ? INFINITY : std::abs(out[i][c] - expected[i][c]));
        EXPECT_LE(worst, std::ldexp(48.0, -16)) << e.width << "×" << e.height << "×" << e.layers;
    }
}

// Where the first k levels above a pair of neighbours know nothing (every pixel the bilinear
// chain reads there has w = 0), each push step halves the pair's difference, and level k's values
// differ by at most the range R: |Δ| ≤ R·2^-k. Checked on two fields: the warp-like parts, and
// sharp 0/1 discs (where blocky, nearest-parent push would leave jumps).
TEST_F(FieldExtension, NeighbourDifferencesHalveWithEachEmptyLevel) {
    const vbr::FieldExtent e = kParts;
    std::vector<std::vector<glm::vec4>> fields{warp_field(5)};
    {
        std::vector<vbr::Blob> discs;
        for (uint32_t k = 0; k < e.layers; ++k) discs.push_back({{90.0 + 200.0 * k, 100.0 + 140.0 * k}, {12.0, 12.0}});
        const std::vector<vbr::Blob> far_discs = {{{560.0, 420.0}, {9.0, 9.0}}, {{60.0, 400.0}, {9.0, 9.0}}, {{600.0, 60.0}, {9.0, 9.0}}};
        std::vector<glm::vec4> sharp = vbr::make_blob_field(e, discs, [](uint32_t, glm::dvec2) { return glm::dvec3(0.0); }, 1e-9);
        const std::vector<glm::vec4> ones = vbr::make_blob_field(e, far_discs, [](uint32_t, glm::dvec2) { return glm::dvec3(1.0); }, 1e-9);
        for (size_t i = 0; i < sharp.size(); ++i)
            if (ones[i].w > 0.0f) sharp[i] = ones[i];
        fields.push_back(sharp);
    }
    for (const std::vector<glm::vec4>& field : fields) {
        const std::vector<glm::vec4> out = extend(field, e);
        const auto pulled = vbr::reference::pull_levels(std::vector<glm::dvec4>(field.begin(), field.end()), e);
        const std::vector<Range> ranges = known_ranges(field, e);
        // How many levels, from 0, the pair's bilinear footprint [x0, x1] × [y0, y1] knows nothing in.
        auto empty_levels = [&](uint32_t k, glm::uvec2 lo, glm::uvec2 hi) {
            for (size_t m = 0; m < pulled.size(); ++m) {
                const auto& level = pulled[m];
                for (uint32_t y = lo.y; y <= hi.y; ++y)
                    for (uint32_t x = lo.x; x <= hi.x; ++x)
                        if (level.at(k, x, y).w > 0.0) return int(m);
                if (m + 1 == pulled.size()) return int(m);
                const glm::uvec2 last(pulled[m + 1].width - 1, pulled[m + 1].height - 1);
                lo = glm::uvec2(glm::max((glm::ivec2(lo) - 1) >> 1, glm::ivec2(0)));
                hi = glm::min(glm::uvec2(((glm::ivec2(hi) - 1) >> 1) + 1), last);
            }
            return int(pulled.size() - 1);
        };
        double worst = 0;  // |Δ| / (R·2^-k), must stay ≤ 1
        size_t pairs = 0;
        for (uint32_t k = 0; k < e.layers; ++k) {
            const glm::dvec3 range = ranges[k].high - ranges[k].low;
            const double r = std::max({range.x, range.y, range.z});
            for (uint32_t y = 0; y < e.height; ++y)
                for (uint32_t x = 0; x < e.width; ++x)
                    for (glm::uvec2 step : {glm::uvec2(1, 0), glm::uvec2(0, 1)}) {
                        const glm::uvec2 q = glm::uvec2(x, y) + step;
                        if (q.x >= e.width || q.y >= e.height) continue;
                        const int levels = empty_levels(k, {x, y}, q);
                        if (levels == 0) continue;
                        ++pairs;
                        const glm::dvec3 d = glm::abs(glm::dvec3(out[index(e, k, x, y)]) - glm::dvec3(out[index(e, k, q.x, q.y)]));
                        const double bound = r * std::ldexp(1.0, -levels) * (1.0 + 1e-5) + 1e-6 * r;
                        worst = std::max(worst, std::max({d.x, d.y, d.z}) / bound);
                    }
        }
        std::printf("%zu neighbour pairs above empty levels: worst |Δ| / (R·2^-k) = %.3f\n", pairs, worst);
        EXPECT_GT(pairs, 500000u);
        EXPECT_LE(worst, 1.0);
    }
}

// A linear ramp known on a disc: just outside, the extension continues it (within the few pixels
// the first pyramid levels average over); far away it flattens instead of extrapolating (it
// stays within the ramp's values on the disc, as every convex combination must).
TEST_F(FieldExtension, ARampIsContinuedAtTheDiscButNotExtrapolated) {
    const vbr::FieldExtent e{640, 480, 1};
    const double slope = 0.1;  // pixels of displacement per pixel
    const vbr::Blob disc{{321.0, 237.0}, {80.0, 80.0}};
    auto ramp = [&](glm::dvec2 p) { return glm::dvec3(slope * (p.x - disc.centre.x), -slope * (p.y - disc.centre.y), 0.0); };
    const std::vector<glm::vec4> field =
        vbr::make_blob_field(e, {disc}, [&](uint32_t, glm::dvec2 p) { return ramp(p); }, 1e-9);
    const std::vector<glm::vec4> out = extend(field, e);
    double border = 0, far = 0;
    for (uint32_t y = 1; y + 1 < e.height; ++y)
        for (uint32_t x = 1; x + 1 < e.width; ++x) {
            const size_t i = index(e, 0, x, y);
            if (field[i].w > 0.0f) continue;
            const bool next_to_disc = field[i - 1].w > 0.0f || field[i + 1].w > 0.0f || field[i - e.width].w > 0.0f ||
                                      field[i + e.width].w > 0.0f;
            const glm::dvec3 error = glm::abs(glm::dvec3(out[i]) - ramp({x + 0.5, y + 0.5}));
            if (next_to_disc) border = std::max(border, std::max(error.x, error.y) / slope);
            far = std::max({far, std::abs(double(out[i].x)), std::abs(double(out[i].y))});
        }
    std::printf("ramp: worst error next to the disc %.2f px of ramp, largest |v| away from it %.3f (on the disc ≤ %.3f)\n",
                border, far, slope * disc.axes.x);
    // Not a theorem (a border pixel can draw a little from any level): for a convex region much
    // larger than the first levels' blocks, a pixel next to it takes its value mostly from levels
    // 1–3, whose blocks are at most 8 pixels wide, so it stays within 8 pixels' worth of the ramp.
    EXPECT_LE(border, 8.0);
    EXPECT_LE(far, slope * disc.axes.x * (1.0 + 1e-6)) << "push–pull extrapolated the ramp";
}

// Per-pass GPU times: medians over 7 runs after a warm-up (lavapipe on a shared machine swings).
TEST_F(FieldExtension, OnePassPerLevelAndDirectionTimedAt640x480x3) {
    const std::vector<glm::vec4> field = warp_field(1);
    graph::TransientPool pool(gpu_context());
    std::vector<std::string> expected;
    for (int l = 1; l <= 10; ++l) expected.push_back("vbr.extend.pull.l" + std::to_string(l));
    for (int l = 9; l >= 0; --l) expected.push_back("vbr.extend.push.l" + std::to_string(l));
    std::vector<std::vector<double>> ms(expected.size());
    std::vector<double> totals;
    for (int run = 0; run < 8; ++run) {  // the first run compiles pipelines and allocates
        graph::FrameGraph graph(&gpu_context(), &pool);
        std::vector<glm::vec4> out;
        gpu_run::read_into(graph, "test.extended",
                           vbr::add_field_extension(graph, gpu_run::upload(graph, "test.field", field), kParts), out);
        ASSERT_TRUE(graph.compile().ok());
        std::vector<std::string> live;
        for (const std::string& name : graph.live_pass_names())
            if (name.rfind("vbr.extend.", 0) == 0) live.push_back(name);
        ASSERT_EQ(live, expected);
        auto ran = graph.execute();
        ASSERT_TRUE(ran.ok()) << ran.error().reason;
        if (run == 0) continue;
        size_t p = 0;
        for (const auto& pass : graph.profile().passes)
            if (pass.name.rfind("vbr.extend.", 0) == 0) ms[p++].push_back(pass.ms);
        totals.push_back(graph.profile().stage_ms("vbr.extend."));
    }
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    for (size_t p = 0; p < expected.size(); ++p) std::printf("  %-22s %7.3f ms\n", expected[p].c_str(), median(ms[p]));
    std::printf("vbr.extend.* at 640x480x3: median %.2f ms (min %.2f) on %s\n", median(totals),
                *std::min_element(totals.begin(), totals.end()), gpu_context().info().name.c_str());
    RecordProperty("vbr.extend.ms", std::to_string(median(totals)));
}
