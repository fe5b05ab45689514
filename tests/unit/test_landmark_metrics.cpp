// NME (compute/landmarks/landmark_metrics.h) on inputs whose answer is known by hand.
#include <gtest/gtest.h>

#include "compute/landmarks/landmark_metrics.h"

using namespace headon::landmarks;

namespace {

// A face whose outer eye corners are 100 px apart.
LandmarkPoints truth_face() {
    LandmarkPoints p{};
    for (int i = 0; i < kLandmarkCount; ++i) p[size_t(i)] = {200.0 + 2 * i, 300.0 + (i % 7)};
    p[kOuterEyeRight] = {250, 280};
    p[kOuterEyeLeft] = {350, 280};
    return p;
}

}  // namespace

TEST(LandmarkNme, AShiftOfFivePixelsOnAHundredPixelEyeDistanceIsFivePercent) {
    const LandmarkPoints truth = truth_face();
    LandmarkPoints predicted = truth;
    for (auto& q : predicted) q += glm::dvec2(3, 4);  // 5 px each
    EXPECT_NEAR(nme(predicted, truth).value(), 0.05, 1e-12);
    EXPECT_NEAR(nme(predicted, truth, inner_points()).value(), 0.05, 1e-12);
    EXPECT_NEAR(nme(truth, truth).value(), 0.0, 1e-15);
}

TEST(LandmarkNme, TheNormaliserIsTheTruthsNotThePredictions) {
    const LandmarkPoints truth = truth_face();
    LandmarkPoints predicted = truth;
    predicted[kOuterEyeLeft].x += 100;  // one point 100 px off; the normaliser stays 100
    EXPECT_NEAR(nme(predicted, truth).value(), 1.0 / 68, 1e-12);
    EXPECT_NEAR(nme(predicted, truth, inner_points()).value(), 1.0 / 51, 1e-12);
}

TEST(LandmarkNme, InnerPointsLeaveTheJawOutAndTheMaskLeavesPointsOut) {
    const LandmarkPoints truth = truth_face();
    LandmarkPoints predicted = truth;
    for (int i = 0; i < kFirstInnerLandmark; ++i) predicted[size_t(i)].y += 20;  // the jaw 20 px off
    EXPECT_NEAR(nme(predicted, truth).value(), 17.0 * 20 / 68 / 100, 1e-12);
    EXPECT_NEAR(nme(predicted, truth, inner_points()).value(), 0.0, 1e-15);
    NmeOptions masked;
    masked.use.assign(kLandmarkCount, true);
    for (int i = 0; i < 10; ++i) masked.use[size_t(i)] = false;  // 7 jaw points left, 20 px each
    EXPECT_NEAR(nme(predicted, truth, masked).value(), 7.0 * 20 / 58 / 100, 1e-12);
}

TEST(LandmarkNme, DegenerateInputsAreErrors) {
    LandmarkPoints truth = truth_face();
    EXPECT_FALSE(nme(truth, truth, {.first = 30, .last = 20}).ok());
    EXPECT_FALSE(nme(truth, truth, {.first = 0, .last = 68}).ok());
    NmeOptions none;
    none.use.assign(kLandmarkCount, false);
    EXPECT_FALSE(nme(truth, truth, none).ok());
    NmeOptions wrong;
    wrong.use.assign(10, true);
    EXPECT_FALSE(nme(truth, truth, wrong).ok());
    truth[kOuterEyeLeft] = truth[kOuterEyeRight];
    auto degenerate = nme(truth, truth);
    ASSERT_FALSE(degenerate.ok());
    EXPECT_NE(degenerate.error().reason.find("outer eye corners"), std::string::npos);
}
