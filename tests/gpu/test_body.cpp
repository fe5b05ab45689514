// The rig's deformation on the GPU (lavapipe in CI), validation on: the conformance checks `headon
// conformance` prints (body.morph + body.skin against deform_reference.h), for two seeds, a head
// turn that moves the head but not the lower body, and the deformed buffers drawn by raster.mesh
// in the same graph.
#include <cmath>
#include <cstdio>

#include "compute/body/body_conformance.h"
#include "compute/body/deform_passes.h"
#include "compute/common/gpu_run.h"
#include "compute/raster/raster_passes.h"
#include "compute/raster/raster_reference.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;

class Body : public headon::test::GpuTest {};

TEST_F(Body, DeformationConformsToTheCpuReference) {
    graph::TransientPool pool(gpu_context());
    for (uint32_t seed : {1u, 2u}) {
        const auto checks = body::check_body_kernels(gpu_context(), pool, seed);
        ASSERT_EQ(checks.size(), 3u);
        for (const auto& c : checks) {
            EXPECT_TRUE(c.passed) << c.name << ": max " << c.max_err << " rms " << c.rms_err << " tol " << c.tolerance
                                  << " " << c.detail;
            char value[32];
            std::snprintf(value, sizeof(value), "%.3g %s", c.max_err, c.unit.c_str());
            RecordProperty(c.name + ".max_err", value);
        }
    }
}

// A head turn moves the head and (nearly) not the lower body: the skinning weights and the chain together.
TEST_F(Body, AHeadTurnMovesTheHeadAndLeavesTheTorso) {
    const body::RigScene scene = body::make_rig_scene(3);
    auto rig = body::RigGpu::create(gpu_context(), scene.mesh, scene.morph, scene.weights, scene.skeleton);
    ASSERT_TRUE(rig.ok()) << rig.error().reason;
    body::RigPose pose;
    pose.expression = scene.morph.rest_weights;
    pose.rotations[size_t(io::JointId::head)] = glm::dvec3(0.0, 0.5, 0.0);  // a turn about the vertical
    graph::TransientPool pool(gpu_context());
    std::vector<glm::vec4> positions;
    auto ran = gpu_run::run_once(gpu_context(), pool, [&](graph::FrameGraph& graph) {
        gpu_run::read_into(graph, "test.positions", rig->add_deformation(graph, pose).positions, positions);
    });
    ASSERT_TRUE(ran.ok()) << ran.error().reason;
    ASSERT_EQ(positions.size(), scene.mesh.positions.size());
    double top = 0, bottom = 0;
    for (size_t v = 0; v < positions.size(); ++v) {
        const double moved = glm::length(glm::dvec3(positions[v]) - glm::dvec3(scene.mesh.positions[v]));
        if (scene.mesh.positions[v].y < -0.1) top = std::max(top, moved);        // the top of the head
        if (scene.mesh.positions[v].y > 0.3) bottom = std::max(bottom, moved);  // below the torso joint
    }
    EXPECT_GT(top, 0.03) << "the head did not turn";
    // Heat diffusion has global support: a little head weight leaks into the lower body (≤ 2.5 %
    // here, 18 cm from the neck bone; it moves 5 % of the head's displacement), not nothing.
    EXPECT_LT(bottom, 0.1 * top) << "the lower body moved with the head";
}

// The deformation's output is what raster.mesh reads, in one graph: its depth target against a CPU
// ray cast of the reference-deformed mesh.
TEST_F(Body, TheRasterPassDrawsTheDeformedMeshInTheSameGraph) {
    const body::RigScene scene = body::make_rig_scene(4);
    auto rig = body::RigGpu::create(gpu_context(), scene.mesh, scene.morph, scene.weights, scene.skeleton);
    ASSERT_TRUE(rig.ok()) << rig.error().reason;
    std::vector<glm::uvec4> triangles;
    for (const glm::uvec3& t : scene.mesh.triangles) triangles.emplace_back(t, 0u);
    const Intrinsics k{.fx = 300, .fy = 300, .cx = 80, .cy = 60, .width = 160, .height = 120};
    graph::TransientPool pool(gpu_context());
    std::vector<float> depth;
    auto ran = gpu_run::run_once(gpu_context(), pool, [&](graph::FrameGraph& graph) {
        const body::DeformedBuffers deformed = rig->add_deformation(graph, scene.pose);
        const raster::MeshRasterInput mesh{.positions = deformed.positions,
                                           .triangles = gpu_run::upload(graph, "test.triangles", triangles),
                                           .triangle_count = uint32_t(triangles.size()),
                                           .normals = deformed.normals};
        const raster::RasterTargets t = raster::add_mesh_raster(graph, {.intrinsics = k}, mesh);
        gpu_run::read_into(graph, "test.depth", graph.copy_image_to_new_buffer("test.depth.copy", t.depth), depth);
    });
    ASSERT_TRUE(ran.ok()) << ran.error().reason;
    ASSERT_EQ(depth.size(), size_t(k.width * k.height));

    const auto expected = body::reference::deform(scene.mesh.positions, scene.mesh.normals, scene.morph, scene.weights,
                                                  scene.skeleton, scene.pose);
    raster::reference::RaycastImage cast = raster::reference::RaycastImage::empty(k);
    raster::reference::raycast_mesh(cast, k, expected.positions, scene.mesh.triangles, glm::dmat4(1.0), 0.05);
    size_t both = 0, agree = 0;
    for (size_t i = 0; i < depth.size(); ++i) {
        if (depth[i] == 0.0f || cast.depth[i] == 0.0) continue;
        ++both;
        agree += std::abs(double(depth[i]) - cast.depth[i]) < 1e-3 ? 1 : 0;
    }
    EXPECT_GT(both, 2000u) << "the deformed tube should cover much of the image";
    EXPECT_GT(double(agree), 0.98 * double(both)) << agree << " of " << both << " pixels within 1 mm";
}
