// The face tracker's host-side pieces: landmarks lifted by the depth frame, and the evaluation
// against ground truth (compute/facetrack).
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/facetrack/face_tracker.h"
#include "compute/facetrack/track_eval.h"
#include "face_model_fixture.h"

using namespace headon;

namespace {

const Intrinsics k_camera{.fx = 500, .fy = 500, .cx = 320, .cy = 240, .width = 640, .height = 480};

}  // namespace

TEST(FaceTrackLifting, TakesTheWindowMedianAndSkipsTheJawAndHoles) {
    Image<uint16_t> depth(640, 480);
    for (auto& d : depth.pixels) d = 800;
    depth.at(101, 100) = 2000;  // an outlier in the window of the landmark at (101.5, 100.5)
    for (int y = 195; y <= 205; ++y)
        for (int x = 195; x <= 205; ++x) depth.at(x, y) = 0;  // a hole under landmark 18
    landmarks::LandmarkPoints points{};
    for (auto& p : points) p = {320.5, 240.5};
    points[17] = {101.5, 100.5};
    points[18] = {200.5, 200.5};
    const std::vector<glm::vec4> lifted = facetrack::lift_landmarks_by_depth(points, depth, k_camera);
    ASSERT_EQ(lifted.size(), 68u - 17u);  // the jaw contour 0–16 is not lifted
    EXPECT_EQ(lifted[0].w, 1.0f);
    EXPECT_NEAR(lifted[0].z, 0.8f, 1e-6);  // the median, not the outlier
    EXPECT_NEAR(lifted[0].x, (101.5 - 320.0) / 500.0 * 0.8, 1e-6);
    EXPECT_EQ(lifted[1].w, 0.0f);  // nothing valid in its window
    EXPECT_EQ(lifted[2].w, 1.0f);
    EXPECT_NEAR(lifted[2].y, (240.5 - 240.0) / 500.0 * 0.8, 1e-6);
}

TEST(FaceTrackEvaluation, MeasuresPoseAndExpressionErrorsAndCountsLostFrames) {
    HEADON_REQUIRE_FACE_MODEL(f);
    const face::FaceModel& model = f->model;
    std::vector<facetrack::FaceTruth> truth(3);
    std::vector<facetrack::TrackedFace> tracked(3);
    for (size_t i = 0; i < truth.size(); ++i) {
        truth[i].head_to_camera = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 0.0, 0.8));
        truth[i].expression.assign(model.expression_count, 0.0);
        truth[i].expression[3] = 0.5;
        truth[i].landmark_visible.fill(true);
        tracked[i].tracked = true;
        tracked[i].expression.assign(model.expression_count, 0.0);
        tracked[i].model_to_camera = truth[i].head_to_camera;
    }
    // Frame 0: 3 mm off sideways; frame 1: 2° about y and weight 3 at 0.3 instead of 0.5; frame 2 lost.
    tracked[0].model_to_camera = glm::translate(glm::dmat4(1.0), glm::dvec3(0.003, 0.0, 0.8));
    tracked[0].expression[3] = 0.5;
    tracked[1].model_to_camera = truth[1].head_to_camera * glm::rotate(glm::dmat4(1.0), glm::radians(2.0), glm::dvec3(0, 1, 0));
    tracked[1].expression[3] = 0.3;
    tracked[2].tracked = false;
    facetrack::TrackedFace exact = tracked[0];
    exact.model_to_camera = truth[0].head_to_camera;
    for (size_t i = 0; i < truth.size(); ++i) truth[i].landmarks_2d = facetrack::project_model_landmarks(model, exact, k_camera);
    const facetrack::FaceTrackEvaluation e = facetrack::evaluate_face_tracking(model, k_camera, truth, tracked);
    EXPECT_EQ(e.lost_frames, 1u);
    ASSERT_EQ(e.frames.size(), 3u);
    EXPECT_NEAR(e.frames[0].rotation_deg, 0.0, 1e-6);
    EXPECT_NEAR(e.frames[0].translation_mm, 3.0, 1e-9);
    EXPECT_NEAR(e.frames[1].rotation_deg, 2.0, 1e-9);
    EXPECT_NEAR(e.frames[1].translation_mm, 0.0, 1e-9);
    EXPECT_NEAR(e.frames[1].expression_mae, 0.2 / double(model.expression_count), 1e-12);
    EXPECT_NEAR(e.expr_mae, 0.1 / double(model.expression_count), 1e-12);
    EXPECT_NEAR(e.expr_mae_active, 0.1, 1e-12);  // the one active weight: 0 and 0.2 off
    EXPECT_NEAR(e.head_rot_median_deg, 1.0, 1e-6);
    // 3 mm at about 0.7–0.8 m, fx = 500: 1.9–2.1 px for every landmark.
    EXPECT_GT(e.frames[0].landmark_px, 1.8);
    EXPECT_LT(e.frames[0].landmark_px, 2.2);
    EXPECT_GT(e.frames[1].landmark_px, 0.5);  // 2° about the model's origin moves the face by millimetres
}

