// Every GPU kernel against its CPU reference, on a synthetic scene and on real 7-Scenes frames,
// validation on: the same checks `headon conformance` prints.
#include "compute/conformance/inputs.h"
#include "compute/depth/depth_conformance.h"
#include "compute/depth/registration.h"
#include "compute/icp/icp_conformance.h"
#include "conformance_checks.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;
using headon::test::expect_all_pass;
using headon::test::conformance_inputs;

class Conformance : public headon::test::GpuTest {};

TEST_F(Conformance, DepthKernelsSynthetic) {
    graph::TransientPool pool(gpu_context());
    expect_all_pass(depth::check_depth_kernels(gpu_context(), pool, conformance_inputs().synthetic.target), 7);
}

TEST_F(Conformance, DepthKernelsRealKinect) {
    graph::TransientPool pool(gpu_context());
    expect_all_pass(depth::check_depth_kernels(gpu_context(), pool, conformance_inputs().real.target), 7);
}

// Synthetic pairs add both alignments against the true motion (rotation, translation per method).
TEST_F(Conformance, IcpKernelsSynthetic) {
    graph::TransientPool pool(gpu_context());
    expect_all_pass(icp::check_icp_kernels(gpu_context(), pool, conformance_inputs().synthetic), 11);
}

TEST_F(Conformance, IcpKernelsSyntheticLargeMotion) {
    graph::TransientPool pool(gpu_context());
    expect_all_pass(icp::check_icp_kernels(gpu_context(), pool, conformance_inputs().synthetic_large_motion), 11);
}

TEST_F(Conformance, IcpKernelsRealKinect) {
    graph::TransientPool pool(gpu_context());
    expect_all_pass(icp::check_icp_kernels(gpu_context(), pool, conformance_inputs().real), 7);
}

TEST_F(Conformance, IcpRefusesDegenerateSystems) {
    graph::TransientPool pool(gpu_context());
    expect_all_pass({icp::check_icp_degenerate(gpu_context(), pool)}, 1);
}

TEST_F(Conformance, DepthRegistrationIntoAnotherCamera) {
    graph::TransientPool pool(gpu_context());
    expect_all_pass(depth::check_registration(gpu_context(), pool, conformance_inputs().synthetic.target), 2);
    expect_all_pass(depth::check_registration(gpu_context(), pool, conformance_inputs().real.target), 2);
}
