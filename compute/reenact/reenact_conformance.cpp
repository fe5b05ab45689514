#include "compute/reenact/reenact_conformance.h"

#include <cmath>
#include <random>

#include "compute/common/gpu_run.h"
#include "compute/reenact/mouth_warp.h"

namespace headon::reenact {

namespace {

constexpr int k_source_w = 200, k_source_h = 150, k_out_w = 240, k_out_h = 180;

// An open mouth's inner lips: corners 60 and 64, upper lip 61–63, lower 65–67 facing them.
LipPolygon random_lips(std::mt19937& rng, int width, int height) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const glm::dvec2 centre(width * (0.3 + 0.4 * unit(rng)), height * (0.3 + 0.4 * unit(rng)));
    const double half_width = 15 + 25 * unit(rng), half_open = 3 + 15 * unit(rng), tilt = 0.4 * (unit(rng) - 0.5);
    const glm::dvec2 along(std::cos(tilt), std::sin(tilt)), down(-std::sin(tilt), std::cos(tilt));
    const double xs[8] = {-1, -0.5, 0, 0.5, 1, 0.5, 0, -0.5};
    const double ys[8] = {0, -1, -1.1, -1, 0, 1, 1.1, 1};
    LipPolygon p;
    for (int k = 0; k < 8; ++k)
        p[k] = centre + half_width * xs[k] * along + half_open * ys[k] * (0.8 + 0.4 * unit(rng)) * down;
    return p;
}

}  // namespace

std::vector<conformance::Check> check_reenact_kernels(gpu::Context& context, graph::TransientPool& pool, uint32_t seed) {
    std::mt19937 rng(seed * 7919u + 3u);
    std::uniform_int_distribution<int> level(0, 255);
    conformance::ErrorStats colour_err;
    size_t inside = 0, one_sided = 0;
    for (int scene = 0; scene < 3; ++scene) {
        std::vector<uint32_t> source(size_t(k_source_w) * k_source_h);
        for (uint32_t& w : source) w = uint32_t(level(rng)) | uint32_t(level(rng)) << 8 | uint32_t(level(rng)) << 16 | 255u << 24;
        const LipPolygon target = random_lips(rng, k_out_w, k_out_h), from = random_lips(rng, k_source_w, k_source_h);
        const auto push = mouth_warp_geometry(target, from, k_out_w, k_out_h, k_source_w, k_source_h);
        if (!push) return {{"reenact.mouth_warp", INFINITY, INFINITY, 1, false, "levels", "the procedural mouth was not open"}};
        std::vector<uint32_t> gpu;
        std::vector<float> gpu_mask;
        auto ran = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
            const auto words = gpu_run::upload(graph, "reenact.conformance.source", source);
            const MouthWarpOutput warp = add_mouth_warp(graph, words, *push);
            gpu_run::read_into(graph, "reenact.conformance.warped", warp.warped, gpu);
            gpu_run::read_into(graph, "reenact.conformance.mask", warp.mask, gpu_mask);
        });
        if (!ran || gpu.size() != size_t(k_out_w) * k_out_h || gpu_mask.size() != gpu.size())
            return {{"reenact.mouth_warp", INFINITY, INFINITY, 1, false, "levels", ran ? "the GPU returned the wrong size" : ran.error().reason}};
        std::vector<float> expected_mask;
        const std::vector<uint32_t> expected = reference::mouth_warp(source, *push, &expected_mask);
        for (size_t i = 0; i < expected.size(); ++i) {
            const bool in_cpu = (expected[i] >> 24) != 0, in_gpu = (gpu[i] >> 24) != 0;
            if (in_cpu != in_gpu || (in_cpu && expected_mask[i] != gpu_mask[i])) ++one_sided;
            if (!in_gpu && gpu_mask[i] != 0.0f) colour_err.add(255.0);  // a mask outside the fan
            if (!in_cpu || !in_gpu) continue;
            ++inside;
            for (int ch = 0; ch < 3; ++ch)
                colour_err.add(double(int((gpu[i] >> (8 * ch)) & 255u)) - double(int((expected[i] >> (8 * ch)) & 255u)));
        }
    }
    if (double(one_sided) > 0.005 * double(std::max<size_t>(inside, 1))) colour_err.add(255.0);
    return {colour_err.check("reenact.mouth_warp", 1.0, "levels",
                             std::to_string(inside) + " pixels inside on both sides in 3 scenes, " + std::to_string(one_sided) +
                                 " inside (or in the copied core) on one side only")};
}

}  // namespace headon::reenact
