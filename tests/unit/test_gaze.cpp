// compute/gaze without a GPU: the eye model's geometry (round trip, an independent perspective
// projection of a 3-D eye, signs), the lid opening, the blink detector and F1, and the pupil
// search's CPU reference on a drawn disc whose centre is known.
#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "compute/gaze/blink.h"
#include "compute/gaze/gaze_geometry.h"
#include "compute/gaze/gaze_reference.h"
#include "engine/util/pixel_packing.h"

using namespace headon;
using namespace headon::gaze;

namespace {

glm::dmat3 head_rotation(double yaw_deg, double pitch_deg, double roll_deg) {
    glm::dmat4 r = glm::rotate(glm::dmat4(1.0), glm::radians(yaw_deg), glm::dvec3(0, 1, 0));
    r = r * glm::rotate(glm::dmat4(1.0), glm::radians(pitch_deg), glm::dvec3(1, 0, 0));
    r = r * glm::rotate(glm::dmat4(1.0), glm::radians(roll_deg), glm::dvec3(0, 0, 1));
    return glm::dmat3(r);
}

// A frontal-ish face's eye landmarks: corners `width` px apart around `centre`, lids `opening` × width apart.
landmarks::LandmarkPoints eye_points(glm::dvec2 centre0, glm::dvec2 centre1, double width, double opening) {
    landmarks::LandmarkPoints p{};
    for (int e = 0; e < 2; ++e) {
        const glm::dvec2 c = e == 0 ? centre0 : centre1;
        const double out = e == 0 ? 1.0 : -1.0;  // eye 0's temple is toward +x in the image of a frontal face
        const EyeLandmarks l = eye_landmarks(e);
        const double h = 0.5 * opening * width;
        p[l.outer] = c + glm::dvec2(0.5 * width * out, 0), p[l.inner] = c - glm::dvec2(0.5 * width * out, 0);
        p[l.upper0] = c + glm::dvec2(0.17 * width * out, -h), p[l.upper1] = c + glm::dvec2(-0.17 * width * out, -h);
        p[l.lower1] = c + glm::dvec2(0.17 * width * out, h), p[l.lower0] = c + glm::dvec2(-0.17 * width * out, h);
    }
    return p;
}

}  // namespace

TEST(GazeGeometry, ForwardThenInverseRecoversTheGazeForATurnedHead) {
    const GazeParams params;
    const EyeCorners corners{{350, 200}, {330, 201}};
    for (const glm::dvec3& head : {glm::dvec3(0, 0, 0), glm::dvec3(25, -10, 5), glm::dvec3(-30, 12, -8)})
        for (double yaw : {-20.0, -5.0, 0.0, 12.0, 25.0})
            for (double pitch : {-10.0, 0.0, 8.0}) {
                const glm::dmat3 r = head_rotation(head.x, head.y, head.z);
                const glm::dvec2 pupil = pupil_for_gaze(0, {yaw, pitch}, corners, r, params);
                const GazeAngles back = eye_gaze(0, pupil, corners, r, params);
                EXPECT_NEAR(back.yaw_deg, yaw, 1e-6) << "head " << head.x << " " << head.y;
                EXPECT_NEAR(back.pitch_deg, pitch, 1e-6);
            }
}

TEST(GazeGeometry, PerspectiveViewOfA3dEyeGivesItsGazeWithinADegree) {
    // An eye built in 3-D from the model's own proportions, at 0.8 m and off the optical axis,
    // projected through a pinhole (not the weak-perspective model the estimator inverts).
    const GazeParams params;
    const Intrinsics camera{.fx = 570.3, .fy = 570.3, .cx = 320, .cy = 240, .width = 640, .height = 480};
    const double w = 0.028;  // eye width, metres
    for (const glm::dvec3& head : {glm::dvec3(0, 0, 0), glm::dvec3(20, 8, 0), glm::dvec3(-15, -6, 4)})
        for (double yaw : {-15.0, 0.0, 15.0})
            for (double pitch : {-8.0, 0.0, 8.0}) {
                const glm::dmat3 r = head_rotation(head.x, head.y, head.z);
                const glm::dvec3 position(0.05, -0.03, 0.8);  // the corners' midpoint in the camera
                auto to_pixel = [&](const glm::dvec3& head_point) {
                    const glm::dvec3 c = position + r * (w * head_point);
                    return glm::dvec2(camera.fx * c.x / c.z + camera.cx, camera.fy * c.y / c.z + camera.cy);
                };
                const EyeCorners corners{to_pixel({0.5, 0, 0}), to_pixel({-0.5, 0, 0})};  // eye 0: temple at +x
                const glm::dvec3 centre(params.pupil_rest.x, params.pupil_rest.y, params.pupil_rest.z + params.eyeball_radius);
                const glm::dvec2 pupil = to_pixel(centre + params.eyeball_radius * gaze_direction({yaw, pitch}));
                const glm::dmat3 view = view_rotation(camera, 0.5 * (corners.outer + corners.inner)) * r;
                const GazeAngles back = eye_gaze(0, pupil, corners, view, params);
                EXPECT_LT(angle_between_deg(back, {yaw, pitch}), 1.0) << "head " << head.x << " gaze " << yaw << " " << pitch;
            }
}

TEST(GazeGeometry, SignsFollowTheStudioConvention) {
    const GazeParams params;
    const EyeCorners corners{{350, 200}, {330, 200}};  // eye 0 of a frontal face: temple at larger x
    const glm::dvec2 rest = pupil_for_gaze(0, {0, 0}, corners, glm::dmat3(1.0), params);
    // The subject's left is the camera's +x for a face toward the camera (head x = camera x).
    EXPECT_GT(eye_gaze(0, rest + glm::dvec2(2, 0), corners, glm::dmat3(1.0), params).yaw_deg, 5.0);
    EXPECT_GT(eye_gaze(0, rest + glm::dvec2(0, -2), corners, glm::dmat3(1.0), params).pitch_deg, 5.0);  // image up = pitch up
    EXPECT_NEAR(angle_between_deg({10, 0}, {-10, 0}), 20.0, 1e-9);
}

TEST(GazeGeometry, LidOpeningIsLidDistanceOverWidthAndIgnoresHeadYaw) {
    const auto p = eye_points({340, 200}, {300, 200}, 20, 0.3);
    EXPECT_NEAR(lid_opening(p, 0, glm::dmat3(1.0)), 0.3, 1e-12);
    EXPECT_NEAR(lid_opening(p, 1, glm::dmat3(1.0)), 0.3, 1e-12);
    // The same eye seen with the head turned 40°: the image width shrinks by cos 40°, the opening does not.
    auto turned = p;
    for (int i = 36; i < 48; ++i) turned[i].x = 320 + (p[i].x - 320) * std::cos(glm::radians(40.0));
    EXPECT_NEAR(lid_opening(turned, 0, head_rotation(40, 0, 0)), 0.3, 1e-9);
    EXPECT_GT(lid_opening(turned, 0, glm::dmat3(1.0)), 0.35);
}

TEST(Blink, ClosesOnlyWhenBothEyesDropBelowHalfTheirOpenLevel) {
    GazeParams params;
    params.open_ratio_prior = 0.35;
    BlinkDetector blinks(params);
    for (int i = 0; i < 30; ++i) EXPECT_FALSE(blinks.update({0.25, 0.26}).closed);  // this person's open eye: 0.25
    EXPECT_NEAR(blinks.open_reference(0), 0.25, 1e-12);
    const BlinkState half = blinks.update({0.15, 0.15});
    EXPECT_NEAR(half.closure[0], 0.4, 1e-9);
    EXPECT_FALSE(half.closed);
    const BlinkState shut = blinks.update({0.05, 0.04});
    EXPECT_NEAR(shut.closure[0], 0.8, 1e-9);
    EXPECT_TRUE(shut.closed);
    EXPECT_FALSE(blinks.update({0.02, 0.25}).closed);  // one eye (a wink or a bad fit) is not a blink
    EXPECT_NEAR(blinks.open_reference(0), 0.25, 1e-12);  // three low frames do not move the 90th percentile
}

TEST(Blink, F1CountsFramesAndRefusesMismatchedSizes) {
    const BinaryScore s = score_binary({true, true, false, false, true}, {true, false, true, false, true});
    EXPECT_EQ(s.true_positive, 2);
    EXPECT_EQ(s.false_positive, 1);
    EXPECT_EQ(s.false_negative, 1);
    EXPECT_NEAR(s.f1(), 4.0 / 6.0, 1e-12);
    EXPECT_EQ(score_binary({false}, {false}).f1(), 1.0);
    EXPECT_THROW(score_binary({true}, {true, false}), std::invalid_argument);
}

TEST(GazeReference, FindsADrawnDarkDiscSubPixel) {
    const int w = 160, h = 120;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int trial = 0; trial < 4; ++trial) {
        const auto points = eye_points({110, 60}, {50, 60}, 30, 0.45);
        const glm::dvec2 truth[2] = {glm::dvec2(110 + 3 * unit(rng), 60 + 1.5 * unit(rng)), glm::dvec2(50 + 3 * unit(rng), 60 + 1.5 * unit(rng))};
        const GazeParams params;
        const PupilRegions regions = make_pupil_regions(points, params);
        const double r = params.iris_radius * 30;
        Image<glm::u8vec3> image(w, h);
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                // Anti-aliased by 8×8 supersampling, so the centre is defined below a pixel.
                double dark[2] = {0, 0};
                for (int s = 0; s < 64; ++s) {
                    const glm::dvec2 p(i + (s % 8 + 0.5) / 8, j + (s / 8 + 0.5) / 8);
                    for (int e = 0; e < 2; ++e) dark[e] += glm::length(p - truth[e]) < r ? 1.0 / 64 : 0.0;
                }
                const double level = 230 - 180 * std::max(dark[0], dark[1]);
                image.pixels[size_t(j) * w + size_t(i)] = glm::u8vec3(uint8_t(std::lround(level)));
            }
        std::vector<uint32_t> words;
        pack_rgba_words(image, words);
        const auto pupils = reference::select_pupils(reference::pupil_scores(words, w, h, regions), regions);
        for (int e = 0; e < 2; ++e) {
            ASSERT_TRUE(pupils[e].found);
            EXPECT_LT(glm::length(pupils[e].position - truth[e]), 0.15) << "trial " << trial << " eye " << e;
            EXPECT_GT(pupils[e].score, 0.5);
        }
    }
}

TEST(GazeReference, LidPolygonTestAndRegions) {
    const auto points = eye_points({110, 60}, {50, 60}, 30, 0.4);
    const PupilRegions regions = make_pupil_regions(points, GazeParams{});
    EXPECT_TRUE(reference::inside_lids(regions.eyes[0], {110, 60}));
    EXPECT_FALSE(reference::inside_lids(regions.eyes[0], {110, 68}));  // below the lower lid (6 px from the centre)
    EXPECT_FALSE(reference::inside_lids(regions.eyes[0], {50, 60}));   // the other eye
    EXPECT_EQ(regions.eyes[1].first, regions.eyes[0].grid_w * regions.eyes[0].grid_h);
    EXPECT_EQ(regions.candidates, regions.eyes[1].first + regions.eyes[1].grid_w * regions.eyes[1].grid_h);
    // A 30-px eye is wider than 96 candidates at the default 0.25 px: the step grows to fit the grid.
    EXPECT_NEAR(regions.eyes[0].grid.z, 30.0 / 95.0, 1e-6);
    EXPECT_LE(regions.eyes[0].grid_w, 96u);
}
