// compute/eyes: the gaze segmentation on a synthetic appearance signal with known fixations and
// blinks, the texture median, the gaze metric and the pose errors (no GPU).
#include <algorithm>
#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "compute/eyes/eye_crop.h"
#include "compute/eyes/eye_textures.h"
#include "compute/eyes/gaze_metrics.h"
#include "compute/eyes/gaze_segmentation.h"

namespace headon::eyes {
namespace {

constexpr int k_targets = 15;
constexpr size_t k_dims = 60;

// A recording of K fixations with irregular lengths (a real user's timing), a two-frame saccade
// into each, and blinks toward one closed appearance; the truth of every frame alongside.
struct Signal {
    std::vector<std::vector<float>> frames;
    std::vector<GazeTruth> truth;
    std::vector<double> closure;
};

Signal make_signal(uint32_t seed) {
    std::mt19937 random(seed);
    std::normal_distribution<float> noise(0.f, 0.01f);
    std::uniform_int_distribution<int> length(16, 26);
    // Neighbouring targets differ a little (the iris moves ~1 pixel per 10°), the closed eye a lot.
    std::vector<std::vector<float>> means(k_targets, std::vector<float>(k_dims));
    std::vector<float> closed(k_dims);
    std::uniform_real_distribution<float> base(0.2f, 0.8f);
    for (size_t j = 0; j < k_dims; ++j) means[0][j] = base(random), closed[j] = base(random);
    std::normal_distribution<float> step(0.f, 0.04f);
    for (int k = 1; k < k_targets; ++k)
        for (size_t j = 0; j < k_dims; ++j) means[size_t(k)][j] = means[size_t(k) - 1][j] + step(random);
    Signal s;
    for (int k = 0; k < k_targets; ++k) {
        const int frames = length(random);
        for (int f = 0; f < frames; ++f) {
            std::vector<float> x(k_dims);
            const bool saccade = k > 0 && f < 2;
            const float a = saccade ? (f + 1) / 3.f : 1.f;
            for (size_t j = 0; j < k_dims; ++j)
                x[j] = (k > 0 ? (1 - a) * means[size_t(k) - 1][j] : 0.f) + (k > 0 ? a : 1.f) * means[size_t(k)][j] + noise(random);
            s.frames.push_back(std::move(x));
            GazeTruth t;
            if (!saccade) t.fixation = k;
            s.truth.push_back(t);
            s.closure.push_back(0);
        }
    }
    // Four blinks (8 frames: close, hold, open) at seeded places, one per quarter.
    const double profile[] = {0.2, 0.7, 1.0, 1.0, 0.8, 0.55, 0.3, 0.1};
    for (int b = 0; b < 4; ++b) {
        const size_t at = s.frames.size() * size_t(b) / 4 + 10 + size_t(random() % 40);
        for (size_t f = 0; f < 8; ++f) {
            const double w = profile[f];
            // The lid covers a fraction w of the eye: that fraction of the values become the closed ones.
            const size_t covered = size_t(std::lround(w * k_dims));
            for (size_t j = 0; j < covered; ++j) s.frames[at + f][j] = closed[j] + noise(random);
            s.closure[at + f] = w;
            s.truth[at + f].closed = w > 0.5;
        }
    }
    return s;
}

TEST(EyeGazeSegmentation, FindsFixationsAndBlinksOfAnIrregularRecording) {
    for (uint32_t seed = 1; seed <= 5; ++seed) {
        const Signal s = make_signal(seed);
        const GazeSegmentation g = segment_gaze(s.frames, 30.0);
        EXPECT_TRUE(g.blinks_found);
        const GazeScore score = score_gaze(g.labels, s.truth, k_targets);
        // Every scored frame but those a blink hides at the half-closed boundary.
        EXPECT_GE(score.accuracy(), 0.98) << "seed " << seed;
        // Clearly closed frames are closed, clearly open ones are not; near half closed either may be.
        for (size_t i = 0; i < s.frames.size(); ++i) {
            if (s.closure[i] > 0.65) EXPECT_EQ(g.labels[i], k_targets) << "seed " << seed << " frame " << i;
            if (s.closure[i] < 0.35) EXPECT_NE(g.labels[i], k_targets) << "seed " << seed << " frame " << i;
        }
    }
}

TEST(EyeGazeSegmentation, NoBlinkMeansNoClosedFrame) {
    Signal clean = make_signal(7);
    // Undo the blinks: each blink frame shows the open frame just before the blink.
    for (size_t i = 1; i < clean.frames.size(); ++i)
        if (clean.closure[i] > 0) clean.frames[i] = clean.frames[i - 1];
    const GazeSegmentation g = segment_gaze(clean.frames, 30.0);
    EXPECT_FALSE(g.blinks_found);
    for (int label : g.labels) EXPECT_LT(label, k_targets);
}

TEST(EyeGazeSegmentation, PiecewiseConstantSplitsAreExactOnCleanSteps) {
    std::vector<std::vector<float>> frames;
    const std::vector<size_t> starts = {0, 5, 6, 14, 30};
    for (size_t s = 0; s < starts.size(); ++s) {
        const size_t end = s + 1 < starts.size() ? starts[s + 1] : 40;
        for (size_t i = starts[s]; i < end; ++i) frames.push_back({float(s % 2), float(s) * 0.1f});
    }
    std::vector<float> weights(frames.size(), 1.f);
    EXPECT_EQ(piecewise_constant_splits(frames, weights, 5), starts);
    // A frame of weight 0 does not pull a split, however far off it is.
    frames[20] = {100.f, -100.f};
    weights[20] = 0.f;
    EXPECT_EQ(piecewise_constant_splits(frames, weights, 5), starts);
    EXPECT_THROW(piecewise_constant_splits(frames, std::vector<float>(frames.size(), 0.f), 2), std::invalid_argument);
}

TEST(EyeCrop, PlaneFacesTheCameraAndSamplesWhereItsPointsProject) {
    // Eyes 64 mm apart at 0.8 m in front of an identity pose: landmarks on two rings of 6 points.
    std::array<glm::dvec3, k_eye_landmarks> points{};
    for (int i = 0; i < 12; ++i) {
        const double cx = i < 6 ? -0.032 : 0.032, a = 2 * M_PI * (i % 6) / 6;
        points[size_t(i)] = {cx + 0.012 * std::cos(a), 0.005 * std::sin(a), 0.8};
    }
    const glm::dmat4 pose(1.0);
    auto g = make_crop_geometry(points, pose, 128);
    ASSERT_TRUE(g);
    EXPECT_NEAR(glm::length(g->center - glm::dvec3(0, 0, 0.8)), 0, 1e-12);
    EXPECT_NEAR(glm::length(g->x_axis - glm::dvec3(1, 0, 0)), 0, 1e-12);  // toward the subject's left eye
    EXPECT_NEAR(glm::length(g->y_axis - glm::dvec3(0, 1, 0)), 0, 1e-12);  // down the face
    EXPECT_NEAR(g->pixel_m * g->width, k_crop_width_per_eye_distance * 0.064, 1e-12);
    EXPECT_EQ(g->height, int(std::lround(k_crop_height_per_eye_distance * 0.064 / g->pixel_m)));
    // An image whose red channel is x − 192 and green y (linear over the eyes): the crop reads back where each crop
    // pixel's point projects (bilinear on a linear ramp is exact).
    const Intrinsics k{570.3, 570.3, 320, 240, 640, 480};
    Image<glm::u8vec3> image(640, 480);
    for (int y = 0; y < 480; ++y)
        for (int x = 0; x < 640; ++x) image.at(x, y) = glm::u8vec3(uint8_t(std::clamp(x - 192, 0, 255)), uint8_t(std::clamp(y, 0, 255)), 0);
    const Image<glm::vec3> crop = crop_eyes(image, k, *g, pose);
    ASSERT_EQ(crop.width, 128);
    for (int j : {3, g->height / 2}) {
        for (int i : {10, 64, 100}) {
            const glm::dvec3 p = g->center + ((i + 0.5 - 64) * g->x_axis + (j + 0.5 - 0.5 * g->height) * g->y_axis) * g->pixel_m;
            const double u = k.fx * p.x / p.z + k.cx - 0.5, v = k.fy * p.y / p.z + k.cy - 0.5;  // pixel-centre coordinates
            EXPECT_NEAR(crop.at(i, j).x * 255.0, u - 192, 0.02) << i << "," << j;
            EXPECT_NEAR(crop.at(i, j).y * 255.0, v, 0.02) << i << "," << j;
        }
    }
    // Lifting the projections of the points back onto a flat depth image at 0.8 m gives the points.
    std::array<glm::dvec2, k_eye_landmarks> pixels{};
    for (size_t p = 0; p < points.size(); ++p)
        pixels[p] = {k.fx * points[p].x / points[p].z + k.cx, k.fy * points[p].y / points[p].z + k.cy};
    auto lifted = lift_points(pixels, Image<float>(640, 480, 0.8f), k, pose);
    ASSERT_TRUE(lifted);
    // To the float depth image's rounding of 0.8 m (1.2e-8 m).
    for (size_t p = 0; p < points.size(); ++p) EXPECT_NEAR(glm::length((*lifted)[p] - points[p]), 0, 1e-7);
    EXPECT_FALSE(lift_points(pixels, Image<float>(640, 480, 0.f), k, pose));  // no proxy under the eyes
}

TEST(EyeTextures, MedianIgnoresAMinorityOfOutliers) {
    std::vector<Image<glm::vec3>> crops(5, Image<glm::vec3>(3, 2, glm::vec3(0.5f)));
    crops[0].at(1, 1) = glm::vec3(1.f);   // a blink frame in the class
    crops[1].at(1, 1) = glm::vec3(0.f);
    crops[2].at(2, 0) = glm::vec3(0.9f);
    crops[3].at(2, 0) = glm::vec3(0.7f);
    crops[4].at(2, 0) = glm::vec3(0.6f);
    std::vector<const Image<glm::vec3>*> members;
    for (const auto& c : crops) members.push_back(&c);
    const Image<glm::vec3> m = median_texture(members);
    EXPECT_FLOAT_EQ(m.at(1, 1).x, 0.5f);
    EXPECT_FLOAT_EQ(m.at(2, 0).y, 0.6f);  // of 0.5, 0.5, 0.9, 0.7, 0.6
    EXPECT_FLOAT_EQ(m.at(0, 0).z, 0.5f);
    members.pop_back();                   // even count: the mean of the middle pair (0.5, 0.7)
    EXPECT_FLOAT_EQ(median_texture(members).at(2, 0).x, 0.6f);
    const Image<glm::u8vec3> rgb = to_rgb8(m);
    EXPECT_EQ(rgb.at(0, 0), glm::u8vec3(128));
}

TEST(EyeGazeMetric, ScoresFixationAndClosedFramesAndCountsTransitionsAsWrong) {
    std::vector<GazeTruth> truth(6);
    truth[0].fixation = 0;
    truth[1].fixation = 0;
    // truth[2]: a saccade (no class, open): not scored whatever the label
    truth[3].fixation = 1;
    truth[4].fixation = 1, truth[4].closed = true;
    truth[5].closed = true;  // a blink during a saccade
    const std::vector<int> labels = {0, k_transition, 1, 1, 15, 1};
    const GazeScore s = score_gaze(labels, truth, 15);
    EXPECT_EQ(s.scored, 5u);
    EXPECT_EQ(s.correct, 3u);  // frames 0, 3, 4
    EXPECT_EQ(s.unlabelled, 1u);
    EXPECT_EQ(s.unlabelled_scored, 1u);
    EXPECT_EQ(s.closed_truth, 2u);
    EXPECT_EQ(s.closed_correct, 1u);
    EXPECT_DOUBLE_EQ(s.accuracy(), 0.6);
}

TEST(EyeGazeMetric, PoseErrorsAtAPoint) {
    const glm::dmat4 truth = glm::translate(glm::dmat4(1.0), glm::dvec3(0.1, 0, 0.8));
    const glm::dmat4 est = glm::rotate(glm::dmat4(1.0), glm::radians(2.0), glm::dvec3(0, 1, 0)) * truth;
    const PoseErrors e = pose_errors({est}, {truth}, glm::dvec3(0, 0, 0));
    EXPECT_NEAR(e.rotation_deg[0], 2.0, 1e-9);
    // The point sits at (0.1, 0, 0.8) in the camera; a 2° turn about the camera's y moves it by 2·r·sin(1°).
    EXPECT_NEAR(e.translation_mm[0], 1000 * 2 * std::sqrt(0.01 + 0.64) * std::sin(glm::radians(1.0)), 1e-6);
}

}  // namespace
}  // namespace headon::eyes
