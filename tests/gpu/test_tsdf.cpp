// The TSDF and marching-cubes kernels against their CPU references (the checks `headon
// conformance` prints), validation on, and the volume's capacity error.
#include "compute/common/synthetic_scene.h"
#include "compute/conformance/inputs.h"
#include "compute/icp/icp_passes.h"
#include "compute/common/gpu_run.h"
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
