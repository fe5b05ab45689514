// The synthetic studio's CPU parts (compute/synth), no GPU: the sensor's depth noise against its
// stated model, determinism of the noise, the projector shadow, and the scenarios' scripts
// (the swivel spans −90°…+90° with the actor rigid, the gaze grid visits all 15 classes).
#include <cmath>
#include <set>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "compute/synth/scenario.h"
#include "compute/synth/sensor.h"

using namespace headon;

namespace {
const std::vector<std::string> k_names = {"eyeBlink_L", "eyeBlink_R", "jawOpen", "mouthSmile_L", "mouthSmile_R"};

// A fronto-parallel wall at z, with normals facing the camera.
void wall(Image<float>& depth, Image<glm::vec4>& normal, double z) {
    depth = Image<float>(640, 480, float(z));
    normal = Image<glm::vec4>(640, 480, glm::vec4(0, 0, -1, 0));
}
}  // namespace

TEST(SynthSensor, DepthNoiseFollowsTheDisparityModel) {
    const synth::SensorModel s = *synth::sensor_preset("xtion");
    for (double z : {0.8, 1.6}) {
        Image<float> depth;
        Image<glm::vec4> normal;
        wall(depth, normal, z);
        const Image<uint16_t> out = synth::sense_depth(s, depth, normal, 1234);
        double sum = 0, sum_sq = 0;
        size_t n = 0;
        for (int y = 2; y < 478; ++y)
            for (int x = 2; x < 638; ++x) {
                const uint16_t mm = out.at(x, y);
                ASSERT_NE(mm, 0) << "a wall in range, facing the camera, has no holes";
                const double e = mm * 0.001 - z;
                sum += e, sum_sq += e * e, ++n;
            }
        const double mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
        // The model's exact distribution for a constant depth: disparity d0 = f·b/z plus N(0, σ_d),
        // rounded to a step level m, each level m giving round(f·b / (m·step) in mm). Its quantisation
        // is coarser than the noise at these depths (as on the real sensor: walls show depth bands),
        // so the output is biased by where d0 falls between levels; the mean and spread are integrated
        // from the model rather than approximated.
        const double fb = s.intrinsics.fx * s.baseline_m, d0 = fb / z, sd_d = s.disparity_sigma_px, q = s.disparity_step_px;
        auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
        double m1 = 0, m2 = 0;
        for (long m = std::lround((d0 - 8 * sd_d) / q); m <= std::lround((d0 + 8 * sd_d) / q); ++m) {
            const double p = phi(((m + 0.5) * q - d0) / sd_d) - phi(((m - 0.5) * q - d0) / sd_d);
            const double value = std::round(fb / (m * q) * 1000.0) * 0.001 - z;
            m1 += p * value, m2 += p * value * value;
        }
        const double expected_sd = std::sqrt(m2 - m1 * m1);
        std::printf("z %.1f m: sd %.3f mm (model %.3f mm; sigma_z %.3f mm before quantisation), mean %.3f mm (model %.3f mm)\n", z,
                    sd * 1e3, expected_sd * 1e3, s.depth_sigma_m(z) * 1e3, mean * 1e3, m1 * 1e3);
        EXPECT_NEAR(sd, expected_sd, 0.03 * expected_sd);
        EXPECT_NEAR(mean, m1, 5 * expected_sd / std::sqrt(double(n)) + 2e-5);
    }
}

TEST(SynthSensor, NoiseIsAFunctionOfTheKeyAndTheProjectorCastsAShadow) {
    const synth::SensorModel s = *synth::sensor_preset("kinect");
    Image<float> depth;
    Image<glm::vec4> normal;
    wall(depth, normal, 2.0);
    for (int y = 200; y < 280; ++y)
        for (int x = 300; x < 380; ++x) depth.at(x, y) = 0.8f;  // a box in front of the wall
    const auto a = synth::sense_depth(s, depth, normal, 7), b = synth::sense_depth(s, depth, normal, 7),
               c = synth::sense_depth(s, depth, normal, 8);
    EXPECT_EQ(a.pixels, b.pixels);
    EXPECT_NE(a.pixels, c.pixels);
    // Shadow width f·b·(1/z_near − 1/z_far) = 525 · 0.075 · (1.25 − 0.5) ≈ 29.5 px, left of the box.
    int holes = 0;
    for (int x = 250; x < 300; ++x) holes += a.at(x, 240) == 0;
    EXPECT_NEAR(holes, 29.5, 2.5);
    EXPECT_NE(a.at(390, 240), 0);  // right of the box: lit
    const std::vector<uint32_t> grey(640 * 480, 0xff808080u);
    EXPECT_EQ(synth::sense_colour(s, grey, 640, 480, 3).pixels, synth::sense_colour(s, grey, 640, 480, 3).pixels);
    EXPECT_NE(synth::sense_colour(s, grey, 640, 480, 3).pixels, synth::sense_colour(s, grey, 640, 480, 4).pixels);
}

TEST(SynthScenario, SwivelIsRigidAndSpansTheHalfTurn) {
    const synth::Skeleton k;
    const uint32_t n = 31;
    const auto first = synth::animate(synth::Scenario::body_calibration, 9, 0, n, 30, k_names, k);
    const auto last = synth::animate(synth::Scenario::body_calibration, 9, n - 1, n, 30, k_names, k);
    auto yaw = [](const glm::dmat4& m) { return std::atan2(m[2][0], m[0][0]) * 180 / M_PI; };  // about y
    EXPECT_NEAR(yaw(first.torso_to_camera), -90.0, 1e-9);
    EXPECT_NEAR(yaw(last.torso_to_camera), 90.0, 1e-9);
    const auto b0 = synth::bone_poses(first, k);
    for (uint32_t i = 0; i < n; i += 5) {
        const auto s = synth::animate(synth::Scenario::body_calibration, 9, i, n, 30, k_names, k);
        const auto b = synth::bone_poses(s, k);
        const glm::dmat4 head_motion = b.head * glm::inverse(b0.head), torso_motion = s.torso_to_camera * glm::inverse(first.torso_to_camera);
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) EXPECT_NEAR(head_motion[c][r], torso_motion[c][r], 1e-12);
        for (float w : s.expression) EXPECT_EQ(w, 0.0f);
    }
}

TEST(SynthScenario, EyeCalibrationVisitsEveryGridPointAndBlinks) {
    const synth::Skeleton k;
    const uint32_t n = 600;
    std::set<int> classes;
    double max_closure = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const auto s = synth::animate(synth::Scenario::eye_calibration, 3, i, n, 30, k_names, k);
        if (s.gaze_class >= 0) classes.insert(s.gaze_class);
        max_closure = std::max(max_closure, s.eye_closure[0]);
        EXPECT_EQ(s.expression[0], float(s.eye_closure[0]));  // eyeBlink_L carries the closure
        EXPECT_LE(std::abs(s.gaze_yaw_deg), 20.0 + 1e-9);
    }
    EXPECT_EQ(classes.size(), 15u);
    EXPECT_EQ(max_closure, 1.0);
    EXPECT_FALSE(synth::parse_scenario("dance"));
}
