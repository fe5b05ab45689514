#include "compute/body/body_conformance.h"

#include <cmath>
#include <random>
#include <string>

#include "compute/body/deform_passes.h"
#include "compute/body/skin_weights.h"
#include "compute/common/gpu_run.h"

namespace headon::body {

RigScene make_rig_scene(uint32_t seed) {
    RigScene scene;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.0, 1.0);
    // The tube: y down from −0.2 (the head's top) to 0.4 m, radius narrowing at the neck.
    const uint32_t around = 32, levels = 48;
    for (uint32_t l = 0; l < levels; ++l) {
        const double y = -0.2 + 0.6 * double(l) / double(levels - 1);
        const double radius = y < 0.12 ? (y < 0.05 ? 0.09 : 0.06) : 0.18;
        for (uint32_t a = 0; a < around; ++a) {
            const double angle = 2.0 * M_PI * double(a) / double(around);
            scene.mesh.positions.emplace_back(radius * std::cos(angle), y, radius * std::sin(angle) + 0.8);
            scene.mesh.normals.emplace_back(std::cos(angle), 0.0, std::sin(angle));
        }
    }
    for (uint32_t l = 0; l + 1 < levels; ++l)
        for (uint32_t a = 0; a < around; ++a) {
            const uint32_t i = l * around + a, j = l * around + (a + 1) % around;
            scene.mesh.triangles.emplace_back(i, j, j + around);
            scene.mesh.triangles.emplace_back(i, j + around, i + around);
        }
    scene.skeleton.rest_positions = {glm::dvec3(0.0, 0.25, 0.8), glm::dvec3(0.0, 0.11, 0.8), glm::dvec3(0.0, 0.02, 0.8)};
    auto skinning = compute_skin_weights(scene.mesh, scene.skeleton);
    if (skinning) scene.weights = skinning->weights;
    else scene.weights.assign(scene.mesh.positions.size(), glm::vec3(1.0f, 0.0f, 0.0f));

    const size_t targets = 53;
    for (size_t t = 0; t < targets; ++t) {
        scene.morph.names.push_back("target" + std::to_string(t));
        scene.morph.rest_weights.push_back(0.3 * positive(rng));
    }
    for (uint32_t v = 0; v < scene.mesh.positions.size(); v += 3) scene.morph.vertices.push_back(v);
    for (size_t t = 0; t < targets; ++t)
        for (size_t k = 0; k < scene.morph.vertices.size(); ++k)
            scene.morph.deltas.emplace_back(0.005 * unit(rng), 0.005 * unit(rng), 0.005 * unit(rng));

    for (auto& r : scene.pose.rotations) r = 0.4 / std::sqrt(3.0) * glm::dvec3(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 axis = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
    scene.pose.root = glm::translate(glm::dmat4(1.0), glm::dvec3(0.05, -0.02, 0.03)) * glm::rotate(glm::dmat4(1.0), 0.3, axis);
    for (size_t t = 0; t < targets; ++t) scene.pose.expression.push_back(positive(rng));
    return scene;
}

std::vector<conformance::Check> check_body_kernels(gpu::Context& context, graph::TransientPool& pool, uint32_t seed) {
    const RigScene scene = make_rig_scene(seed);
    std::vector<conformance::Check> checks;
    auto failed = [&](const std::string& reason) {
        for (const char* name : {"body.deform.positions", "body.deform.normals", "body.deform.rest"})
            checks.push_back({name, INFINITY, INFINITY, 0, false, "", reason});
        return checks;
    };
    auto rig = RigGpu::create(context, scene.mesh, scene.morph, scene.weights, scene.skeleton, "body.conformance");
    if (!rig) return failed(rig.error().reason);
    RigPose rest_pose;
    rest_pose.expression = scene.morph.rest_weights;
    std::vector<glm::vec4> posed_positions, posed_normals, rest_positions;
    auto ran = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
        const DeformedBuffers posed = rig->add_deformation(graph, scene.pose);
        gpu_run::read_into(graph, "body.conformance.positions", posed.positions, posed_positions);
        gpu_run::read_into(graph, "body.conformance.normals", posed.normals, posed_normals);
        const DeformedBuffers rest = rig->add_deformation(graph, rest_pose);
        gpu_run::read_into(graph, "body.conformance.rest", rest.positions, rest_positions);
    });
    if (!ran) return failed(ran.error().reason);
    const size_t n = scene.mesh.positions.size();
    if (posed_positions.size() != n || posed_normals.size() != n || rest_positions.size() != n)
        return failed("the GPU returned the wrong number of vertices");

    const reference::Deformed expected = reference::deform(scene.mesh.positions, scene.mesh.normals, scene.morph,
                                                           scene.weights, scene.skeleton, scene.pose);
    conformance::ErrorStats positions, normals, rest;
    for (size_t v = 0; v < n; ++v) {
        positions.add(glm::length(glm::dvec3(posed_positions[v]) - expected.positions[v]));
        normals.add(glm::length(glm::dvec3(posed_normals[v]) - expected.normals[v]));
        rest.add(glm::length(glm::dvec3(rest_positions[v]) - glm::dvec3(scene.mesh.positions[v])));
    }
    const std::string what = std::to_string(n) + " vertices, " + std::to_string(scene.morph.vertices.size()) +
                             " morphed by " + std::to_string(scene.morph.target_count()) + " targets";
    checks.push_back(positions.check("body.deform.positions", 2e-6, "m", what));
    checks.push_back(normals.check("body.deform.normals", 1e-5, "unit", what));
    checks.push_back(rest.check("body.deform.rest", 1e-6, "m", "the rest pose reproduces the proxy"));
    return checks;
}

}  // namespace headon::body
