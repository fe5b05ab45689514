// The pupil search on the GPU (lavapipe in CI, validation on): the conformance checks `headon
// conformance` prints (gaze.pupil_score, gaze.pupil_select against gaze_reference.h) for two seeds,
// and the estimator's whole frame — upload, both passes, readback — on an image with known pupils.
#include <cmath>
#include <cstdio>

#include "compute/gaze/gaze_conformance.h"
#include "compute/gaze/gaze_estimator.h"
#include "compute/gaze/gaze_reference.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;

class Gaze : public headon::test::GpuTest {};

TEST_F(Gaze, PupilSearchConformsToTheCpuReference) {
    graph::TransientPool pool(gpu_context());
    for (uint32_t seed : {1u, 2u}) {
        const auto checks = gaze::check_gaze_kernels(gpu_context(), pool, seed);
        ASSERT_EQ(checks.size(), 2u);
        for (const auto& c : checks) {
            EXPECT_TRUE(c.passed) << c.name << ": max " << c.max_err << " rms " << c.rms_err << " tol " << c.tolerance << " " << c.detail;
            std::printf("seed %u %s: max %.3g %s (tolerance %.3g) %s\n", seed, c.name.c_str(), c.max_err, c.unit.c_str(), c.tolerance,
                        c.detail.c_str());
        }
    }
}

TEST_F(Gaze, EstimatorFindsDrawnPupilsAndTurnsThemIntoGaze) {
    const int w = 160, h = 120;
    const gaze::GazeParams params;
    landmarks::LandmarkPoints points{};
    const glm::dvec2 centres[2] = {{110, 60}, {50, 60}};
    for (int e = 0; e < 2; ++e) {
        const gaze::EyeLandmarks l = gaze::eye_landmarks(e);
        const double out = e == 0 ? 1.0 : -1.0;
        const glm::dvec2 c = centres[e];
        points[l.outer] = c + glm::dvec2(15 * out, 0), points[l.inner] = c - glm::dvec2(15 * out, 0);
        points[l.upper0] = c + glm::dvec2(5 * out, -6), points[l.upper1] = c + glm::dvec2(-5 * out, -6);
        points[l.lower1] = c + glm::dvec2(5 * out, 6), points[l.lower0] = c + glm::dvec2(-5 * out, 6);
    }
    // Both pupils where the model puts a gaze of yaw 10°, pitch 0 for a frontal head.
    glm::dvec2 pupils[2];
    for (int e = 0; e < 2; ++e) pupils[e] = gaze::pupil_for_gaze(e, {10, 0}, gaze::eye_corners(points, e), glm::dmat3(1.0), params);
    // Skin 220, the opening between the lids 110 (sclera in the socket's shade), the iris discs 40.
    const gaze::PupilRegions regions = gaze::make_pupil_regions(points, params);
    Image<glm::u8vec3> image(w, h);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const glm::dvec2 p(i + 0.5, j + 0.5);
            const bool open = gaze::reference::inside_lids(regions.eyes[0], p) || gaze::reference::inside_lids(regions.eyes[1], p);
            const bool dark = glm::length(p - pupils[0]) < 6 || glm::length(p - pupils[1]) < 6;
            image.pixels[size_t(j) * w + size_t(i)] = glm::u8vec3(!open ? 220 : dark ? 40 : 110);
        }
    auto estimator = gaze::GazeEstimator::create(gpu_context(), w, h, params);
    ASSERT_TRUE(estimator) << estimator.error().reason;
    auto estimate = (*estimator)->estimate(image, points, std::nullopt, Intrinsics{});
    ASSERT_TRUE(estimate) << estimate.error().reason;
    for (int e = 0; e < 2; ++e) EXPECT_LT(glm::length(estimate->pupil_px[e] - pupils[e]), 0.35) << "eye " << e;
    EXPECT_TRUE(estimate->valid);
    EXPECT_NEAR(estimate->yaw_deg, 10.0, 2.0);
    EXPECT_NEAR(estimate->pitch_deg, 0.0, 2.0);
    EXPECT_FALSE(estimate->closed);
    // A wrong-sized image is refused with both sizes named.
    auto refused = (*estimator)->estimate(Image<glm::u8vec3>(w / 2, h), points, std::nullopt, Intrinsics{});
    ASSERT_FALSE(refused);
    EXPECT_NE(refused.error().reason.find("80 x 120"), std::string::npos);
}
