// The face-fit kernels on the GPU (lavapipe in CI), validation on: the conformance checks `headon
// conformance` prints, each against the CPU reference (compute/facefit/facefit_conformance.h).
#include <cstdio>

#include "../unit/face_model_fixture.h"
#include <cstring>

#include "compute/common/gpu_run.h"
#include "compute/facefit/face_fit.h"
#include "compute/facefit/facefit_conformance.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;

class FaceFitKernels : public headon::test::GpuTest {};

TEST_F(FaceFitKernels, ConformanceAgainstCpuReference) {
    HEADON_REQUIRE_FACE_MODEL(f);
    graph::TransientPool pool(gpu_context());
    const auto checks = facefit::check_facefit_kernels(gpu_context(), pool, f->model, 1);
    ASSERT_EQ(checks.size(), 4u);
    for (const auto& c : checks) {
        EXPECT_TRUE(c.passed) << c.name << ": max " << c.max_err << " rms " << c.rms_err << " tol " << c.tolerance << " "
                              << c.detail;
        std::printf("%-34s max %.3g rms %.3g (tolerance %.3g %s) %s\n", c.name.c_str(), c.max_err, c.rms_err,
                    c.tolerance, c.unit.c_str(), c.detail.c_str());
    }
    const facefit::FaceFitKernelTimes t = facefit::last_facefit_kernel_times();
    std::printf("GPU ms: closest %.1f, jacobian %.1f, normal equations %.1f, solve %.1f\n", t.closest_points,
                t.jacobian, t.normal_equations, t.solve);
}

// The whole LM fit on the checks' scene (the model fitted to itself at a known identity and
// expression, exact landmarks weighted fully, a start 2° and 5 mm off with the mean face) recovers the face: the
// fitted vertices lie within a fraction of a millimetre of the true ones over the narrow face area.
TEST_F(FaceFitKernels, FitRecoversAKnownFace) {
    HEADON_REQUIRE_FACE_MODEL(f);
    const face::FaceModel& model = f->model;
    facefit::FitScene scene = facefit::make_fit_scene(model, 2);
    ASSERT_TRUE(scene.error.empty()) << scene.error;
    auto model_gpu = face::FaceModelGpu::create(gpu_context(), model);
    ASSERT_TRUE(model_gpu.ok());
    shader::FaceFitState initial{};
    initial.candidate_pose = initial.accepted_pose = glm::mat4(scene.start_pose);
    shader::FaceFitState state{};
    graph::TransientPool pool(gpu_context());
    auto run = gpu_run::run_once(gpu_context(), pool, [&](graph::FrameGraph& g) {
        face::FaceModelBuffers buffers = model_gpu->import(g);
        const facefit::FitProblemBuffers problem = facefit::upload_fit_problem(g, scene.problem);
        facefit::SolveBuffers solve = facefit::create_solve_buffers(g, initial, face::pack_coefficients(model, {}, {}));
        // The machinery on exact data: the landmarks are exact here, so they weigh as much as the
        // dense term throughout (the defaults trust dlib's points only for the start), nothing needs a
        // robust weight, and point-to-plane dominates, as the proxy's vertices are the answer's
        // vertices and a strong point-to-point pull to the nearest one snaps the face onto its
        // neighbours (the defaults give 1.3 mm here; docs/accuracy.md, "Face fit"). The scene's face
        // is not neutral (random expressions × 0.3), while the defaults' expression prior assumes
        // the neutral face of a body calibration (0.59 mm here with it), so the prior is the weak one.
        facefit::FaceFitParams params;
        for (facefit::FitStage& stage : params.stages)
            stage.point_weight = 0.1f, stage.robust_scale_m = 0.0f, stage.landmark_weight = 5.0f;
        params.stages.front().landmark_weight = 20.0f;
        params.expression_weight = 5.0f;
        facefit::add_face_fit(g, model, buffers, scene.problem, problem, solve, params);
        g.add_readback("readback.state", solve.state, [&](const std::byte* data, size_t size) {
            ASSERT_EQ(size, sizeof(state));
            std::memcpy(&state, data, size);
        });
    });
    ASSERT_TRUE(run.ok()) << run.error().reason;
    facefit::FaceFitResult fit;
    fit.model_to_proxy = glm::dmat4(state.accepted_pose);
    fit.identity.assign(state.accepted, state.accepted + model.identity_count);
    fit.expression.assign(state.accepted + model.identity_count, state.accepted + model.target_count());
    const std::vector<double> identity(scene.truth.begin(), scene.truth.begin() + model.identity_count);
    const std::vector<double> expression(scene.truth.begin() + model.identity_count, scene.truth.end());
    const auto fitted = facefit::posed_model(model, fit.identity, fit.expression, fit.model_to_proxy);
    const auto truth = facefit::posed_model(model, identity, expression, scene.true_pose);
    const auto start = facefit::posed_model(model, {}, {}, scene.start_pose);
    double error = 0, start_error = 0;
    const face::FaceRegion* face_region = model.region("narrow_face_area");
    ASSERT_NE(face_region, nullptr);
    for (uint32_t v = face_region->vertex_begin; v < face_region->vertex_end; ++v) {
        error += glm::length(fitted[v] - truth[v]);
        start_error += glm::length(start[v] - truth[v]);
    }
    error *= 1000.0 / double(face_region->vertex_end - face_region->vertex_begin);
    start_error *= 1000.0 / double(face_region->vertex_end - face_region->vertex_begin);
    std::printf("fit: %.3f mm mean over the narrow face area (start %.3f mm), %u accepted, %u rejected, %u singular\n",
                error, start_error, state.accepted_steps, state.rejected_steps, state.failed_solves);
    EXPECT_LT(error, 0.5);
    EXPECT_EQ(state.failed_solves, 0u);
}
