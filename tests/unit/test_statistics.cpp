// The shared order statistics and rotation angle (engine/util/statistics.h, rotation.h): the
// definitions every report relies on, on lists and rotations with known answers.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "engine/util/rotation.h"
#include "engine/util/statistics.h"

using namespace headon;

TEST(Statistics, MedianOfOddAndEvenCounts) {
    EXPECT_EQ(median({}), 0.0);
    EXPECT_EQ(median({3}), 3.0);
    EXPECT_EQ(median({5, 1, 3}), 3.0);
    EXPECT_EQ(median({4, 1, 3, 2}), 2.5);  // the mean of the middle pair, not the upper value
    EXPECT_EQ(median({7, 7, 1, 9}), 7.0);
}

TEST(Statistics, QuantileIsTheNearestRank) {
    std::vector<double> v;
    for (int i = 100; i >= 1; --i) v.push_back(i);  // 1 … 100, reversed
    EXPECT_EQ(quantile(v, 0.95), 95.0);
    EXPECT_EQ(quantile(v, 0.99), 99.0);
    EXPECT_EQ(quantile(v, 1.0), 100.0);
    EXPECT_EQ(quantile(v, 0.0), 1.0);
    EXPECT_EQ(quantile({1, 2, 3, 4}, 0.5), 2.0);  // the lower middle value (at least half at or below)
    EXPECT_EQ(quantile({}, 0.5), 0.0);
    EXPECT_EQ(quantile({1, 2}, 7.0), 2.0);  // q clamped to [0, 1]
}

TEST(Statistics, Mean) {
    EXPECT_EQ(mean({}), 0.0);
    EXPECT_DOUBLE_EQ(mean({1, 2, 3, 6}), 3.0);
}

TEST(Rotation, AngleOfKnownRotations) {
    for (double deg : {0.0, 1e-6, 0.01, 1.0, 45.0, 90.0, 179.0}) {
        const glm::dmat4 r = glm::rotate(glm::dmat4(1.0), glm::radians(deg), glm::normalize(glm::dvec3(1, -2, 0.5)));
        // Relative accuracy holds down to 1e-6°, where acos((tr − 1)/2) would return 0.
        EXPECT_NEAR(rotation_angle_deg(r), deg, 1e-12 + 1e-9 * deg) << deg;
    }
    EXPECT_NEAR(rotation_angle_deg(glm::rotate(glm::dmat4(1.0), glm::radians(180.0), glm::dvec3(0, 0, 1))), 180.0, 1e-9);
}

TEST(Rotation, AngleBetweenPosesIgnoresTranslation) {
    glm::dmat4 a = glm::rotate(glm::dmat4(1.0), glm::radians(30.0), glm::dvec3(0, 1, 0));
    glm::dmat4 b = a * glm::rotate(glm::dmat4(1.0), glm::radians(2.5), glm::dvec3(1, 0, 0));
    b[3] = glm::dvec4(1, 2, 3, 1);
    EXPECT_NEAR(rotation_between_deg(a, b), 2.5, 1e-9);
    EXPECT_NEAR(rotation_between_deg(b, a), 2.5, 1e-9);
}

TEST(Rotation, NearlyOrthonormalFloatMatrix) {
    // A float-rounded rotation (orthonormal to ~1e-7) against itself in double: the angle is the
    // rounding, far below 1e-4°, and never NaN.
    const glm::dmat4 r = glm::rotate(glm::dmat4(1.0), glm::radians(37.0), glm::normalize(glm::dvec3(0.3, 1, -0.2)));
    const glm::dmat4 rounded = glm::dmat4(glm::mat4(r));
    const double angle = rotation_between_deg(r, rounded);
    EXPECT_FALSE(std::isnan(angle));
    EXPECT_LT(angle, 1e-4);
}
