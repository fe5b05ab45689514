// The mesh raster pass (compute/raster) on the GPU, validation on: its conformance against the
// CPU ray caster, drawing into earlier targets, and the evaluated face model. The graph-side rules
// for raster passes (no GPU needed) are in tests/unit/test_raster_graph.cpp.
#include <cstdio>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "../unit/face_model_fixture.h"
#include "common/raster_interface.h"
#include "compute/common/gpu_run.h"
#include "compute/face/blendshape_passes.h"
#include "compute/face/blendshape_reference.h"
#include "compute/raster/raster_conformance.h"
#include "compute/raster/raster_passes.h"
#include "compute/raster/synthetic_mesh.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;

class Raster : public headon::test::GpuTest {};

TEST_F(Raster, ConformanceAgainstRayCasting) {
    graph::TransientPool pool(gpu_context());
    const auto checks = raster::check_raster(gpu_context(), pool);
    ASSERT_EQ(checks.size(), 7u);  // five geometric checks, the coverage-only variant, the textured colour
    for (const auto& c : checks) {
        EXPECT_TRUE(c.passed) << c.name << ": max " << c.max_err << " rms " << c.rms_err << " tol " << c.tolerance
                              << " " << c.detail;
        std::printf("%-20s max %.3g rms %.3g %s (tolerance %.3g) %s\n", c.name.c_str(), c.max_err, c.rms_err,
                    c.unit.c_str(), c.tolerance, c.detail.c_str());
        char value[32];
        std::snprintf(value, sizeof(value), "%.3g %s", c.max_err, c.unit.c_str());
        RecordProperty(c.name + ".max_err", value);
    }
    const auto depth = raster::check_raster_depth(gpu_context(), pool);
    EXPECT_TRUE(depth.passed) << depth.detail;
}

namespace {
struct Scene {
    Intrinsics k{300.0, 300.0, 80.0, 60.0, 160, 120};
    raster::SyntheticMesh sphere = raster::make_uv_sphere(0.1f, 16, 32);
    raster::SyntheticMesh grid = raster::make_grid(0.6f, 0.6f, 4, 4);
    glm::mat4 sphere_pose = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, 0.6f));
    glm::mat4 grid_pose = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, 0.8f));
};

// The triangle-id target after drawing the sphere and the grid, in one pass or two.
std::vector<uint32_t> render_ids(graph::TransientPool& pool, const Scene& s, bool two_passes) {
    std::vector<uint32_t> ids;
    auto ok = gpu_run::run_once(gpu_context(), pool, [&](graph::FrameGraph& graph) {
        raster::MeshRasterInput sphere{gpu_run::upload(graph, "sphere.positions", s.sphere.positions),
                                       gpu_run::upload(graph, "sphere.triangles", s.sphere.triangles),
                                       s.sphere.triangle_count(), s.sphere_pose, 0};
        raster::MeshRasterInput grid{gpu_run::upload(graph, "grid.positions", s.grid.positions),
                                     gpu_run::upload(graph, "grid.triangles", s.grid.triangles),
                                     s.grid.triangle_count(), s.grid_pose, 1000};
        raster::RasterView view{s.k};
        raster::RasterTargets t;
        if (two_passes) {
            // The grid (behind) second: the depth test across passes must keep the sphere in front.
            t = raster::add_mesh_raster(graph, view, sphere);
            t = raster::add_mesh_raster(graph, view, std::span<const raster::MeshRasterInput>(&grid, 1), &t);
        } else {
            const raster::MeshRasterInput both[2] = {grid, sphere};
            t = raster::add_mesh_raster(graph, view, both);
        }
        gpu_run::read_into(graph, "ids", graph.copy_image_to_new_buffer("ids.copy", t.triangle_id), ids);
    });
    EXPECT_TRUE(ok.ok()) << (ok ? "" : ok.error().reason);
    return ids;
}
}  // namespace

TEST_F(Raster, SeveralMeshesInOnePassOrDrawnIntoEarlierTargets) {
    graph::TransientPool pool(gpu_context());
    const Scene s;
    const auto one = render_ids(pool, s, false);
    const auto two = render_ids(pool, s, true);
    ASSERT_EQ(one.size(), size_t(s.k.width * s.k.height));
    ASSERT_EQ(two.size(), one.size());
    size_t sphere = 0, grid = 0, empty = 0, differ = 0;
    for (size_t i = 0; i < one.size(); ++i) {
        differ += one[i] != two[i];
        if (one[i] == HEADON_RASTER_EMPTY_TRIANGLE) ++empty;
        else if (one[i] >= 1000) ++grid;
        else ++sphere;
    }
    EXPECT_EQ(differ, 0u);
    // The image centre sees the sphere (in front of the grid); the grid (±0.3 m at 0.8 m) fills the
    // rest of the view (±0.21 m × ±0.16 m there).
    const size_t centre = size_t(s.k.height / 2) * s.k.width + s.k.width / 2;
    EXPECT_LT(one[centre], s.sphere.triangle_count());
    EXPECT_GT(sphere, 1000u);
    EXPECT_GT(grid, 1000u);
    EXPECT_EQ(empty, 0u);
    std::printf("sphere %zu, grid %zu, empty %zu pixels\n", sphere, grid, empty);
}

// The face pipeline end to end: GPU blendshapes (jawOpen) and vertex normals feed the raster pass
// directly (FaceModelBuffers' uvec4 triangles are the layout it reads); the result agrees with
// ray-casting the CPU reference mesh under the same tolerances as the synthetic conformance scene.
TEST_F(Raster, EvaluatedFaceModelAgreesWithRayCasting) {
    HEADON_REQUIRE_FACE_MODEL(f);
    const face::FaceModel& m = f->model;
    auto gpu_model = face::FaceModelGpu::create(gpu_context(), m);
    ASSERT_TRUE(gpu_model.ok()) << gpu_model.error().reason;
    std::vector<float> expression(m.expression_count, 0.0f);
    expression[size_t(m.target_index("jawOpen")) - m.identity_count] = 1.0f;
    const std::vector<float> coefficients = face::pack_coefficients(m, {}, expression);
    std::vector<double> weights(m.target_count(), 0.0);
    weights[size_t(m.target_index("jawOpen"))] = 1.0;
    const auto cpu_positions = face::reference::evaluate(m, weights);
    const auto cpu_normals = face::reference::vertex_normals(m, cpu_positions);

    // The face looks toward −z in model space: in front of the camera it faces it.
    glm::dvec3 centre(0.0);
    for (const auto& p : cpu_positions) centre += p / double(cpu_positions.size());
    const glm::dmat4 pose = glm::translate(glm::dmat4(1.0), glm::dvec3(0.01, -0.02, 0.55) - centre) *
                            glm::translate(glm::dmat4(1.0), centre) *
                            glm::rotate(glm::dmat4(1.0), 0.35, glm::dvec3(0, 1, 0)) *
                            glm::translate(glm::dmat4(1.0), -centre);
    const Intrinsics k{525.0, 525.0, 320.0, 240.0, 640, 480};

    graph::TransientPool pool(gpu_context());
    raster::RasterReadback gpu;
    graph::FrameGraph g(&gpu_context(), &pool);
    face::FaceModelBuffers buffers = gpu_model->import(g);
    face::FaceMesh mesh = face::add_face_evaluation(g, buffers, gpu_run::upload(g, "test.coefficients", coefficients));
    raster::MeshRasterInput input{mesh.positions, buffers.triangles, buffers.triangle_count, glm::mat4(pose), 0,
                                  mesh.normals};
    raster::read_back(g, raster::add_mesh_raster(g, {k}, input), gpu);
    ASSERT_TRUE(g.compile().ok());
    auto run = g.execute();
    ASSERT_TRUE(run.ok()) << run.error().reason;
    std::printf("raster.mesh: %.2f ms for %u triangles at %dx%d on %s\n", g.profile().stage_ms("raster.mesh"),
                buffers.triangle_count, k.width, k.height, gpu_context().info().name.c_str());

    auto ref = raster::reference::RaycastImage::empty(k);
    raster::reference::raycast_mesh(ref, k, cpu_positions, m.triangles, pose, 0.05, 0, cpu_normals);
    const auto checks = raster::compare_with_raycast(gpu, ref, k, "raster.face");
    for (const auto& c : checks) {
        std::printf("%-24s max %.3g rms %.3g %s (tolerance %.3g) %s\n", c.name.c_str(), c.max_err, c.rms_err,
                    c.unit.c_str(), c.tolerance, c.detail.c_str());
        EXPECT_TRUE(c.passed) << c.name << ": " << c.max_err << " " << c.detail;
    }
}
