// The torso tracker on the GPU (lavapipe in CI), validation on: a synthetic seated person (a head
// above a rounded chest with sloping shoulders, a wall behind) builds the proxy; the proxy drawn at
// a known motion is the next frames' depth, and the track must recover that motion.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/body/torso_tracker.h"
#include "engine/util/rotation.h"
#include "gpu_test_context.h"

using namespace headon;
using headon::test::gpu_context;

namespace {

const Intrinsics kCamera{.fx = 570.3, .fy = 570.3, .cx = 320, .cy = 240, .width = 640, .height = 480};

// Depth of the scene along pixel (x, y)'s ray, millimetres: the first hit of a head (an ellipsoid
// whose lowest point, the chin, is at y = +6 cm, 0.8 m away), a chest (an ellipsoid, centre 0.92 m,
// half axes 0.22 × 0.30 × 0.12 m), two shoulders (small ellipsoids beside the neck) and the wall at
// 2.3 m.
Image<uint16_t> seated_person() {
    Image<uint16_t> depth(kCamera.width, kCamera.height);
    for (int y = 0; y < depth.height; ++y)
        for (int x = 0; x < depth.width; ++x) {
            const glm::dvec3 ray((x + 0.5 - kCamera.cx) / kCamera.fx, (y + 0.5 - kCamera.cy) / kCamera.fy, 1.0);
            double z = 2.3;
            auto hit_ellipsoid = [&](glm::dvec3 centre, glm::dvec3 axes) {
                const glm::dvec3 d = ray / axes, o = -centre / axes;
                const double a = glm::dot(d, d), b = 2 * glm::dot(o, d), c = glm::dot(o, o) - 1;
                const double disc = b * b - 4 * a * c;
                if (disc < 0) return;
                const double t = (-b - std::sqrt(disc)) / (2 * a);
                if (t > 0 && t < z) z = t;
            };
            hit_ellipsoid({0, -0.05, 0.80}, {0.08, 0.11, 0.09});  // the head: chin at y = +0.06 m
            hit_ellipsoid({0, 0.45, 0.92}, {0.22, 0.30, 0.12});   // chest
            hit_ellipsoid({-0.17, 0.20, 0.90}, {0.07, 0.05, 0.06});  // shoulders
            hit_ellipsoid({0.17, 0.20, 0.90}, {0.07, 0.05, 0.06});
            depth.at(x, y) = uint16_t(std::lround(z * 1000.0));
        }
    return depth;
}

// The chin at y = +0.06 m, 0.8 m away, and a nose-bridge-to-chin length of 0.1 m.
body::NeckLine neck_line() {
    return {{kCamera.cx + 0.0, kCamera.cy + kCamera.fy * 0.06 / 0.80}, kCamera.fy * 0.10 / 0.80};
}

Image<uint16_t> to_millimetres(const Image<float>& metres, const Image<uint16_t>& background) {
    Image<uint16_t> out = background;
    for (size_t i = 0; i < out.pixels.size(); ++i)
        if (metres.pixels[i] > 0) out.pixels[i] = uint16_t(std::lround(metres.pixels[i] * 1000.0));
    return out;
}

class TorsoTracking : public headon::test::GpuTest {};

}  // namespace

// A 3° turn about the vertical through the chest plus a 1 cm step sideways, reached in three frames,
// is recovered within 0.3° and 2 mm (the sensor-free depth leaves only the millimetre rounding).
TEST_F(TorsoTracking, RecoversAKnownTorsoMotion) {
    body::TorsoParams params;
    params.proxy.calibration_frames = 3;
    auto tracker = body::TorsoTracker::create(gpu_context(), kCamera, params);
    ASSERT_TRUE(tracker.ok()) << tracker.error().reason;
    const Image<uint16_t> rest = seated_person();
    for (int i = 0; i < 3; ++i) ASSERT_TRUE((*tracker)->add_calibration_frame(rest, neck_line()).ok());
    ASSERT_FALSE((*tracker)->building());
    EXPECT_GT((*tracker)->proxy().region.pixels, 20000);

    const Image<uint16_t> wall(kCamera.width, kCamera.height, uint16_t(2300));
    const glm::dvec3 pivot(0, 0.45, 0.92);
    glm::dmat4 truth(1.0);
    for (int step = 1; step <= 3; ++step) {
        const double f = step / 3.0;
        truth = glm::translate(glm::dmat4(1.0), pivot + glm::dvec3(0.01 * f, 0, 0)) *
                glm::rotate(glm::dmat4(1.0), glm::radians(3.0 * f), glm::dvec3(0, 1, 0)) * glm::translate(glm::dmat4(1.0), -pivot);
        auto drawn = (*tracker)->draw_depth(truth);
        ASSERT_TRUE(drawn.ok()) << drawn.error().reason;
        auto tracked = (*tracker)->track(to_millimetres(*drawn, wall), neck_line());
        ASSERT_TRUE(tracked.ok()) << tracked.error().reason;
        EXPECT_FALSE(tracked->lost) << "step " << step;
        EXPECT_EQ(tracked->rejected_steps, 0u) << "step " << step;
    }
    auto last = (*tracker)->track(to_millimetres(*(*tracker)->draw_depth(truth), wall), neck_line());
    ASSERT_TRUE(last.ok());
    EXPECT_LT(rotation_between_deg(last->camera_from_rest, truth), 0.3);
    const glm::dvec3 at_pivot(last->camera_from_rest * glm::dvec4(pivot, 1.0)), true_pivot(truth * glm::dvec4(pivot, 1.0));
    EXPECT_LT(glm::distance(at_pivot, true_pivot) * 1e3, 2.0);
}

// A frame without the body (only the wall) is reported lost and keeps the last pose.
TEST_F(TorsoTracking, AFrameWithoutTheTorsoIsLost) {
    body::TorsoParams params;
    params.proxy.calibration_frames = 1;
    auto tracker = body::TorsoTracker::create(gpu_context(), kCamera, params);
    ASSERT_TRUE(tracker.ok());
    ASSERT_TRUE((*tracker)->add_calibration_frame(seated_person(), neck_line()).ok());
    auto step = (*tracker)->track(Image<uint16_t>(kCamera.width, kCamera.height, uint16_t(2300)), neck_line());
    ASSERT_TRUE(step.ok()) << step.error().reason;
    EXPECT_TRUE(step->lost);
    EXPECT_EQ(step->camera_from_rest, glm::dmat4(1.0));
}


// The photometric term (hybrid ICP against the proxy textured with the averaged colour): a striped
// chest moved as above is recovered as well, and the track uses the colour without validation
// messages. The frame's colour is the rest colour carried along with the motion.
TEST_F(TorsoTracking, RecoversAKnownMotionWithThePhotometricTerm) {
    Image<glm::u8vec3> rest_color(kCamera.width, kCamera.height);
    for (int y = 0; y < rest_color.height; ++y)
        for (int x = 0; x < rest_color.width; ++x) rest_color.at(x, y) = glm::u8vec3((y / 8) % 2 ? 200 : 60, 90, (x / 16) % 2 ? 40 : 160);
    body::TorsoParams params;
    params.proxy.calibration_frames = 2;
    params.icp.icp.method = icp::Method::hybrid;
    auto tracker = body::TorsoTracker::create(gpu_context(), kCamera, params);
    ASSERT_TRUE(tracker.ok()) << tracker.error().reason;
    const Image<uint16_t> rest = seated_person();
    for (int i = 0; i < 2; ++i) ASSERT_TRUE((*tracker)->add_calibration_frame(rest, neck_line(), &rest_color).ok());
    ASSERT_FALSE((*tracker)->proxy().uvs.empty());

    const Image<uint16_t> wall(kCamera.width, kCamera.height, uint16_t(2300));
    const glm::dvec3 pivot(0, 0.45, 0.92);
    glm::dmat4 truth(1.0);
    body::TorsoStep last;
    for (int step = 1; step <= 3; ++step) {
        const double f = step / 3.0;
        truth = glm::translate(glm::dmat4(1.0), pivot + glm::dvec3(0.01 * f, 0, 0)) *
                glm::rotate(glm::dmat4(1.0), glm::radians(3.0 * f), glm::dvec3(0, 1, 0)) * glm::translate(glm::dmat4(1.0), -pivot);
        auto drawn = (*tracker)->draw_depth(truth);
        ASSERT_TRUE(drawn.ok());
        Image<glm::u8vec3> color(kCamera.width, kCamera.height);
        const glm::dmat4 back = glm::inverse(truth);
        for (int y = 0; y < color.height; ++y)
            for (int x = 0; x < color.width; ++x) {
                const double z = drawn->at(x, y);
                if (z <= 0) continue;
                const glm::dvec4 p((x + 0.5 - kCamera.cx) / kCamera.fx * z, (y + 0.5 - kCamera.cy) / kCamera.fy * z, z, 1.0);
                const glm::dvec4 r = back * p;
                const int rx = int(r.x / r.z * kCamera.fx + kCamera.cx), ry = int(r.y / r.z * kCamera.fy + kCamera.cy);
                if (rest_color.contains(rx, ry)) color.at(x, y) = rest_color.at(rx, ry);
            }
        auto tracked = (*tracker)->track(to_millimetres(*drawn, wall), neck_line(), &color);
        ASSERT_TRUE(tracked.ok()) << tracked.error().reason;
        EXPECT_FALSE(tracked->lost);
        last = *tracked;
    }
    EXPECT_LT(rotation_between_deg(last.camera_from_rest, truth), 0.5);
    const glm::dvec3 at_pivot(last.camera_from_rest * glm::dvec4(pivot, 1.0)), true_pivot(truth * glm::dvec4(pivot, 1.0));
    EXPECT_LT(glm::distance(at_pivot, true_pivot) * 1e3, 3.0);
}
