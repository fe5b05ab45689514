// The TSDF and marching-cubes kernels against their CPU references (the checks `headon
// conformance` prints), validation on, and the volume's capacity error.
#include <algorithm>
#include <tuple>

#include "compute/common/synthetic_scene.h"
#include "compute/conformance/inputs.h"
#include "compute/icp/icp_passes.h"
#include "compute/common/gpu_run.h"
#include "compute/mesh/marching_cubes.h"
#include "compute/mesh/mesh_conformance.h"
#include "compute/tsdf/tsdf_conformance.h"
#include "compute/tsdf/tsdf_volume.h"
#include "conformance_checks.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;
using headon::test::expect_all_pass;
using headon::test::conformance_inputs;

class Tsdf : public headon::test::GpuTest {};

TEST_F(Tsdf, KernelsSynthetic) {
    graph::TransientPool pool(gpu_context());
    expect_all_pass(tsdf::check_tsdf_kernels(gpu_context(), pool, conformance_inputs().synthetic), 8);
}

TEST_F(Tsdf, KernelsRealKinect) {
    graph::TransientPool pool(gpu_context());
    expect_all_pass(tsdf::check_tsdf_kernels(gpu_context(), pool, conformance_inputs().real), 8);
}

// A volume too small for the frame reports that it is full, naming its capacity.
TEST_F(Tsdf, FullVolumeIsAnError) {
    graph::TransientPool pool(gpu_context());
    auto volume = tsdf::TsdfVolume::create(gpu_context(), {.voxel_size_m = 0.004f, .max_blocks = 64});
    ASSERT_TRUE(volume.ok()) << volume.error().reason;
    const auto& frame = conformance_inputs().synthetic.target;
    std::vector<float> depth(frame.depth_mm.pixels.size());
    for (size_t i = 0; i < depth.size(); ++i) depth[i] = float(frame.depth_mm.pixels[i]) * 0.001f;
    shader::TsdfCounters counters{};
    const shader::IcpState identity = icp::make_state(glm::mat4(1.0f));
    auto ok = gpu_run::run_once(gpu_context(), pool, [&](graph::FrameGraph& graph) {
        tsdf::VolumeHandles v = volume->import(graph);
        graph::BufferHandle pose = graph.upload_new_buffer("pose", &identity, sizeof(identity));
        volume->add_integrate(graph, v, gpu_run::upload(graph, "depth", depth), {}, pose, glm::mat4(1.0f),
                              frame.intrinsics, 1);
        volume->add_counters_readback(graph, v, counters);
    });
    ASSERT_TRUE(ok.ok()) << ok.error().reason;
    EXPECT_GE(counters.blocks, 64u);
    auto full = volume->check_counters(counters);
    ASSERT_FALSE(full.ok());
    EXPECT_NE(full.error().reason.find("64 blocks"), std::string::npos) << full.error().reason;
}

TEST_F(Tsdf, MarchingCubesSynthetic) {
    graph::TransientPool pool(gpu_context());
    expect_all_pass(mesh::check_mesh_kernels(gpu_context(), pool, conformance_inputs().synthetic.target), 2);
}

TEST_F(Tsdf, MarchingCubesRealKinect) {
    graph::TransientPool pool(gpu_context());
    expect_all_pass(mesh::check_mesh_kernels(gpu_context(), pool, conformance_inputs().real.target), 2);
}

// Marching cubes added to the caller's graph (mesh::add_marching_cubes) in the same submission as
// the fusion that fills the volume gives the mesh extract_mesh gives from a graph of its own.
TEST_F(Tsdf, MarchingCubesInTheCallersGraph) {
    graph::TransientPool pool(gpu_context());
    const tsdf::TsdfParams params{.voxel_size_m = 0.01f, .max_blocks = 4096};
    const auto& frame = conformance_inputs().synthetic.target;
    std::vector<float> depth(frame.depth_mm.pixels.size());
    for (size_t i = 0; i < depth.size(); ++i) depth[i] = float(frame.depth_mm.pixels[i]) * 0.001f;
    const shader::IcpState identity = icp::make_state(glm::mat4(1.0f));
    auto integrate = [&](graph::FrameGraph& graph, tsdf::TsdfVolume& volume, tsdf::VolumeHandles& v) {
        graph::BufferHandle pose = graph.upload_new_buffer("pose", &identity, sizeof(identity));
        volume.add_integrate(graph, v, gpu_run::upload(graph, "depth", depth), {}, pose, glm::mat4(1.0f),
                             frame.intrinsics, 1);
    };

    // Separately: fuse, then extract in a graph of its own.
    auto separate = tsdf::TsdfVolume::create(gpu_context(), params);
    ASSERT_TRUE(separate.ok()) << separate.error().reason;
    shader::TsdfCounters counters{};
    ASSERT_TRUE(gpu_run::run_once(gpu_context(), pool, [&](graph::FrameGraph& graph) {
        tsdf::VolumeHandles v = separate->import(graph);
        integrate(graph, *separate, v);
        separate->add_counters_readback(graph, v, counters);
    }).ok());
    ASSERT_GT(counters.blocks, 0u);
    ASSERT_LT(counters.blocks, params.max_blocks);
    auto reference = mesh::extract_mesh(gpu_context(), pool, *separate, counters.blocks);
    ASSERT_TRUE(reference.ok()) << reference.error().reason;
    ASSERT_GT(reference->mesh.triangles.size(), 100u);

    // Together: one graph fuses and extracts; the buffers are sized for the volume's capacity since
    // the block count is not known on the host before the graph runs.
    auto together = tsdf::TsdfVolume::create(gpu_context(), params);
    ASSERT_TRUE(together.ok()) << together.error().reason;
    mesh::MarchingCubesReadback readback;
    ASSERT_TRUE(gpu_run::run_once(gpu_context(), pool, [&](graph::FrameGraph& graph) {
        tsdf::VolumeHandles v = together->import(graph);
        integrate(graph, *together, v);
        mesh::add_marching_cubes_readback(graph, mesh::add_marching_cubes(graph, *together, v, params.max_blocks), readback);
    }).ok());
    auto mesh = readback.to_mesh();
    ASSERT_TRUE(mesh.ok()) << mesh.error().reason;

    // Vertices come in no particular order: compare them sorted, and the triangles by count.
    auto sorted = [](std::vector<glm::vec3> p) {
        std::sort(p.begin(), p.end(), [](const glm::vec3& a, const glm::vec3& b) {
            return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
        });
        return p;
    };
    EXPECT_EQ(mesh->mesh.triangles.size(), reference->mesh.triangles.size());
    ASSERT_EQ(mesh->mesh.positions.size(), reference->mesh.positions.size());
    EXPECT_TRUE(sorted(mesh->mesh.positions) == sorted(reference->mesh.positions));
}
