#include "compute/vbr/vbr_conformance.h"

#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/body/body_conformance.h"
#include "compute/body/deform_passes.h"
#include "compute/common/gpu_run.h"
#include "compute/raster/raster_passes.h"
#include "compute/vbr/vbr_passes.h"
#include "compute/vbr/vbr_reference.h"

namespace headon::vbr {

namespace {

constexpr ImageSize k_size{160, 120};
const Intrinsics k_camera{.fx = 150, .fy = 150, .cx = 80, .cy = 60, .width = 160, .height = 120};

std::vector<uint32_t> random_words(std::mt19937& rng, size_t count) {
    std::uniform_int_distribution<uint32_t> word;
    std::vector<uint32_t> out(count);
    for (uint32_t& w : out) w = word(rng);
    return out;
}

double level_error(uint32_t gpu_word, const glm::dvec3& expected) {
    double worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double((gpu_word >> (8 * c)) & 0xFFu) - 255.0 * expected[c]));
    return worst;
}

}  // namespace

std::vector<conformance::Check> check_vbr_kernels(gpu::Context& context, graph::TransientPool& pool, uint32_t seed) {
    std::vector<conformance::Check> checks;
    auto failed = [&](const std::string& reason) {
        for (const char* name : {"vbr.cross_project", "vbr.composite", "vbr.baseline"})
            checks.push_back({name, INFINITY, INFINITY, 0, false, "", reason});
        return checks;
    };
    const body::RigScene scene = body::make_rig_scene(seed);
    std::mt19937 rng(seed * 7919u + 17u);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.0, 1.0);

    reference::Proxy proxy;
    for (const glm::uvec3& t : scene.mesh.triangles) proxy.triangles.push_back(t);
    for (size_t v = 0; v < scene.mesh.positions.size(); ++v) {
        proxy.rest.emplace_back(scene.mesh.positions[v]);
        proxy.weights.emplace_back(scene.weights[v]);
        proxy.masks.emplace_back(scene.weights[v]);
    }
    proxy.colours = random_words(rng, proxy.rest.size());
    std::array<glm::dmat4, 9> keyframe_from_rest;
    for (glm::dmat4& m : keyframe_from_rest) {
        const glm::dvec3 axis = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
        const glm::dvec3 centre(0.0, 0.1, 0.8);  // rotate about the tube's middle, so it stays in view
        m = glm::translate(glm::dmat4(1.0), centre + 0.05 / std::sqrt(3.0) * glm::dvec3(unit(rng), unit(rng), unit(rng))) *
            glm::rotate(glm::dmat4(1.0), 0.25 * positive(rng), axis) * glm::translate(glm::dmat4(1.0), -centre);
    }
    shader::VbrKeyframePoses poses{};
    for (size_t i = 0; i < 9; ++i) poses.keyframe_from_rest[i] = glm::mat4(keyframe_from_rest[i]);
    poses.intrinsics = glm::vec4(float(k_camera.fx), float(k_camera.fy), float(k_camera.cx), float(k_camera.cy));

    // The composite's inputs: a random field and random images.
    const size_t plane = k_size.pixels();
    std::vector<glm::vec4> field(part_count * plane);
    for (glm::vec4& f : field) f = glm::vec4(30.0 * unit(rng), 30.0 * unit(rng), -0.2 + 1.2 * positive(rng), 1.0);
    std::array<std::vector<uint32_t>, part_count> keyframes;
    for (auto& k : keyframes) k = random_words(rng, plane);
    const std::vector<uint32_t> background = random_words(rng, plane);

    auto rig = body::RigGpu::create(context, scene.mesh, scene.morph, scene.weights, scene.skeleton, "vbr.conformance.rig");
    if (!rig) return failed(rig.error().reason);
    std::vector<uint32_t> ids, composited, baseline;
    std::vector<glm::vec2> barycentrics;
    std::vector<glm::vec4> gpu_field;
    auto ran = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
        const body::DeformedBuffers deformed = rig->add_deformation(graph, scene.pose);
        std::vector<glm::uvec4> triangles;
        for (const glm::uvec3& t : proxy.triangles) triangles.emplace_back(t, 0u);
        std::vector<glm::vec4> masks;
        for (const glm::dvec3& m : proxy.masks) masks.emplace_back(glm::vec3(m), 0.0f);
        ProxyData data{.triangles = gpu_run::upload(graph, "vbr.conformance.triangles", triangles),
                       .rest = deformed.rest,
                       .weights = deformed.weights,
                       .masks = gpu_run::upload(graph, "vbr.conformance.masks", masks),
                       .colours = gpu_run::upload(graph, "vbr.conformance.colours", proxy.colours)};
        const raster::RasterTargets targets = raster::add_mesh_raster(
            graph, {.intrinsics = k_camera},
            {.positions = deformed.positions, .triangles = data.triangles, .triangle_count = uint32_t(triangles.size())});
        const ProxyCoverage coverage{targets.triangle_id, targets.barycentric};
        gpu_run::read_into(graph, "vbr.conformance.ids", graph.copy_image_to_new_buffer("vbr.conformance.ids.copy", targets.triangle_id), ids);
        gpu_run::read_into(graph, "vbr.conformance.barycentrics",
                           graph.copy_image_to_new_buffer("vbr.conformance.barycentrics.copy", targets.barycentric), barycentrics);
        gpu_run::read_into(graph, "vbr.conformance.field", add_cross_projection(graph, coverage, data, poses, k_size), gpu_field);
        const graph::BufferHandle background_buffer = gpu_run::upload(graph, "vbr.conformance.background", background);
        std::array<graph::BufferHandle, part_count> keyframe_buffers;
        for (uint32_t p = 0; p < part_count; ++p)
            keyframe_buffers[p] = gpu_run::upload(graph, "vbr.conformance.keyframe" + std::to_string(p), keyframes[p]);
        const graph::BufferHandle field_buffer = gpu_run::upload(graph, "vbr.conformance.random_field", field);
        gpu_run::read_into(graph, "vbr.conformance.composite", add_composite(graph, field_buffer, keyframe_buffers, background_buffer, k_size),
                           composited);
        gpu_run::read_into(graph, "vbr.conformance.baseline", add_baseline(graph, coverage, data, background_buffer, k_size), baseline);
    });
    if (!ran) return failed(ran.error().reason);
    if (ids.size() != plane || barycentrics.size() != plane || gpu_field.size() != part_count * plane ||
        composited.size() != plane || baseline.size() != plane)
        return failed("the GPU returned images of the wrong size");

    const reference::Coverage coverage{k_size, ids, barycentrics};
    const std::vector<glm::dvec4> expected_field = reference::cross_project(coverage, proxy, keyframe_from_rest, k_camera);
    conformance::ErrorStats displacement, mask;
    size_t covered = 0;
    for (size_t i = 0; i < expected_field.size(); ++i) {
        const glm::dvec4 e = expected_field[i], g(gpu_field[i]);
        if (e.w != g.w) {
            displacement.add(INFINITY);  // covered on one side only
            continue;
        }
        if (e.w == 0) continue;
        ++covered;
        displacement.add(glm::length(glm::dvec2(g) - glm::dvec2(e)));
        mask.add(g.z - e.z);
    }
    const std::string what = std::to_string(covered / part_count) + " covered pixels";
    conformance::Check cross = displacement.check("vbr.cross_project", 2e-4, "px", what + " × 3 parts");
    if (cross.passed && mask.max() > 1e-5) {
        cross.passed = false;
        cross.detail = "masks differ by " + std::to_string(mask.max());
    }
    checks.push_back(cross);

    std::vector<glm::dvec4> field_d(field.begin(), field.end());
    const std::vector<glm::dvec3> expected_composite =
        reference::composite(field_d, {&keyframes[0], &keyframes[1], &keyframes[2]}, background, k_size);
    conformance::ErrorStats composite_levels, baseline_levels;
    for (size_t i = 0; i < plane; ++i) composite_levels.add(level_error(composited[i], expected_composite[i]));
    checks.push_back(composite_levels.check("vbr.composite", 0.6, "8-bit levels", "random fields over random keyframes, 160×120"));
    const std::vector<glm::dvec3> expected_baseline = reference::baseline(coverage, proxy, background);
    for (size_t i = 0; i < plane; ++i) baseline_levels.add(level_error(baseline[i], expected_baseline[i]));
    checks.push_back(baseline_levels.check("vbr.baseline", 0.6, "8-bit levels", what));
    return checks;
}

}  // namespace headon::vbr
