// The face tracker's kernels on the GPU (lavapipe in CI), validation on: the conformance checks
// `headon conformance` prints (compute/facetrack/track_conformance.h), each against its CPU reference.
#include <cstdio>

#include "../unit/face_model_fixture.h"
#include "compute/facetrack/track_conformance.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;

class FaceTrackKernels : public headon::test::GpuTest {};

TEST_F(FaceTrackKernels, ConformanceAgainstCpuReference) {
    HEADON_REQUIRE_FACE_MODEL(f);
    graph::TransientPool pool(gpu_context());
    const auto checks = facetrack::check_facetrack_kernels(gpu_context(), pool, f->model, 1);
    // The projective correspondences, the windowed blendshapes, the RGB-only 2-D landmarks and photometric term, then the face fit's four kernels in the
    // tracker's narrow layout.
    ASSERT_EQ(checks.size(), 8u);
    for (const auto& c : checks) {
        EXPECT_TRUE(c.passed) << c.name << ": max " << c.max_err << " rms " << c.rms_err << " tol " << c.tolerance << " "
                              << c.detail;
        std::printf("%-38s max %.3g rms %.3g (tolerance %.3g %s) %s\n", c.name.c_str(), c.max_err, c.rms_err,
                    c.tolerance, c.unit.c_str(), c.detail.c_str());
    }
}
