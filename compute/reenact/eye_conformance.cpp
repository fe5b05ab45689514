#include "compute/reenact/eye_conformance.h"

#include <cmath>
#include <random>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/common/gpu_run.h"
#include "compute/reenact/eye_warp.h"

namespace headon::reenact {

namespace {

constexpr int k_crop_w = 128, k_crop_h = 45;

// A point of the crop plane, (a, b) metres along its axes from its centre, in the output.
glm::dvec2 project(const eyes::EyeCropGeometry& crop, const Intrinsics& k, const glm::dmat4& colour_from_head, double a, double b) {
    const glm::dvec3 p(colour_from_head * glm::dvec4(crop.center + a * crop.x_axis + b * crop.y_axis, 1.0));
    return {k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy};
}

}  // namespace

std::vector<conformance::Check> check_eye_warp(gpu::Context& context, graph::TransientPool& pool, uint32_t seed) {
    std::mt19937 rng(seed * 104729u + 11u);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_int_distribution<int> level(0, 255);
    const Intrinsics k{.fx = 300, .fy = 300, .cx = 160, .cy = 120, .width = 320, .height = 240};
    eyes::EyeCropGeometry crop;
    crop.center = {0.01, -0.02, 0.04};
    const glm::dmat3 tilt(glm::rotate(glm::dmat4(1.0), 0.1, glm::normalize(glm::dvec3(0.3, 1, 0.2))));
    crop.x_axis = tilt * glm::dvec3(1, 0, 0), crop.y_axis = tilt * glm::dvec3(0, 1, 0);
    crop.pixel_m = 0.0008, crop.width = k_crop_w, crop.height = k_crop_h;
    std::vector<uint32_t> textures(size_t(2) * k_crop_w * k_crop_h);
    for (uint32_t& w : textures) w = uint32_t(level(rng)) | uint32_t(level(rng)) << 8 | uint32_t(level(rng)) << 16 | 255u << 24;

    conformance::ErrorStats colour_err;
    size_t inside = 0, one_sided = 0, mask_differs = 0, region = 0;
    for (int scene = 0; scene < 4; ++scene) {
        const glm::dvec3 axis = glm::normalize(glm::dvec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5));
        glm::dmat4 colour_from_head = glm::rotate(glm::dmat4(1.0), 0.3 * (2 * unit(rng) - 1), axis);
        colour_from_head[3] = glm::dvec4(0.04 * (unit(rng) - 0.5), 0.04 * (unit(rng) - 0.5), 0.45 + 0.3 * unit(rng), 1.0);
        const double open = scene == 3 ? 0.0004 : 0.004 + 0.003 * unit(rng);  // scene 3: shut lids
        landmarks::LandmarkPoints target{};
        const double xs[6] = {-0.014, -0.005, 0.005, 0.014, 0.005, -0.005};
        const double ys[6] = {0, -1, -1, 0, 1, 1};
        for (int eye = 0; eye < 2; ++eye)
            for (int i = 0; i < 6; ++i)
                target[size_t(36 + 6 * eye + i)] = project(crop, k, colour_from_head, (eye == 0 ? -0.03 : 0.03) + xs[i], open * ys[i]);
        auto setup = eye_warp_setup(crop, k, colour_from_head, target, 2);
        if (!setup) return {{"reenact.eye_warp", INFINITY, INFINITY, 1, false, "levels", "the procedural eyes left the frame"}};
        setup->class_current = 1, setup->class_previous = 0, setup->weight_current = 0.37;
        std::vector<uint32_t> gpu_words;
        std::vector<float> gpu_mask;
        auto ran = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
            const EyeWarpImages out = add_eye_warp(graph, gpu_run::upload(graph, "reenact.conformance.eye_textures", textures), *setup);
            gpu_run::read_into(graph, "reenact.conformance.eye_words", out.words, gpu_words);
            gpu_run::read_into(graph, "reenact.conformance.eye_mask", out.mask, gpu_mask);
        });
        const size_t pixels = size_t(k.width) * k.height;
        if (!ran || gpu_words.size() != pixels || gpu_mask.size() != pixels)
            return {{"reenact.eye_warp", INFINITY, INFINITY, 1, false, "levels", ran ? "the GPU returned the wrong size" : ran.error().reason}};
        std::vector<uint32_t> words;
        std::vector<float> mask;
        reference::eye_warp(textures, *setup, words, mask);
        const poisson::PoissonWindow& w = setup->window;
        for (uint32_t y = w.y; y < w.y + w.height; ++y)
            for (uint32_t x = w.x; x < w.x + w.width; ++x) {
                const size_t i = size_t(y) * k.width + x;
                const bool in_cpu = (words[i] >> 24) != 0, in_gpu = (gpu_words[i] >> 24) != 0;
                if (mask[i] > 0) ++region;
                if (mask[i] != gpu_mask[i]) ++mask_differs;
                if (in_cpu != in_gpu) ++one_sided;
                if (!in_cpu || !in_gpu) continue;
                ++inside;
                for (int ch = 0; ch < 3; ++ch)
                    colour_err.add(double(int((gpu_words[i] >> (8 * ch)) & 255u)) - double(int((words[i] >> (8 * ch)) & 255u)));
            }
    }
    if (double(one_sided + mask_differs) > 0.005 * double(std::max<size_t>(inside, 1)) || region == 0) colour_err.add(255.0);
    return {colour_err.check("reenact.eye_warp", 1.0, "levels",
                             std::to_string(inside) + " pixels inside the crop on both sides in 4 scenes, " +
                                 std::to_string(one_sided) + " on one side only; mask " + std::to_string(region) +
                                 " region pixels, " + std::to_string(mask_differs) + " of another value")};
}

}  // namespace headon::reenact
