// The reconstruction measures (compute/eval/reconstruction_eval.h) on cases with known answers:
// pose errors of an exact and of a perturbed trajectory, visibility from synthetic images, and the
// surface errors of a plane against a shifted copy.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "compute/eval/reconstruction_eval.h"

using namespace headon;
using namespace headon::eval;

namespace {

glm::dmat4 pose(double angle_deg, glm::dvec3 axis, glm::dvec3 t) {
    glm::dmat4 m = glm::rotate(glm::dmat4(1.0), glm::radians(angle_deg), glm::normalize(axis));
    m[3] = glm::dvec4(t, 1.0);
    return m;
}

// The actor swivelling about a vertical axis 0.8 m in front of the camera, 10° a frame.
std::vector<glm::dmat4> swivel(int frames) {
    std::vector<glm::dmat4> torso;
    for (int i = 0; i < frames; ++i) torso.push_back(pose(10.0 * i, {0, 1, 0}, {0.05, 0.1, 0.8}));
    return torso;
}

io::TriangleMesh plane(double z, int n = 20) {
    io::TriangleMesh mesh;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) mesh.positions.emplace_back(float(i) / n, float(j) / n, float(z));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t v = uint32_t(j * (n + 1) + i);
            mesh.triangles.emplace_back(v, v + 1, v + n + 2);
            mesh.triangles.emplace_back(v, v + n + 2, v + n + 1);
        }
    return mesh;
}

}  // namespace

TEST(ReconstructionEval, ExactTrajectoryHasNoPoseError) {
    const std::vector<glm::dmat4> torso = swivel(7);
    std::vector<glm::dmat4> camera_to_first;
    for (const auto& t : torso) camera_to_first.push_back(torso[0] * glm::inverse(t));
    const ActorPoseErrors e = actor_pose_errors(torso, camera_to_first);
    EXPECT_LT(e.rot_max_deg, 1e-9);
    EXPECT_LT(e.trans_max_mm, 1e-9);
    EXPECT_LT(e.actor_max_mm, 1e-9);
}

TEST(ReconstructionEval, PerturbedTrajectoryGivesTheKnownErrors) {
    const std::vector<glm::dmat4> torso = swivel(6);
    std::vector<glm::dmat4> camera_to_first;
    // Frame i's estimate is off by a rotation of 0.1·i degrees about x at the camera, plus 1 mm·i along z.
    for (size_t i = 0; i < torso.size(); ++i)
        camera_to_first.push_back(torso[0] * glm::inverse(torso[i]) * pose(0.1 * double(i), {1, 0, 0}, {0, 0, 0.001 * double(i)}));
    const ActorPoseErrors e = actor_pose_errors(torso, camera_to_first);
    // Errors 0, 0.1, …, 0.5 degrees and 0 … 5 mm: the median of six is the mean of the middle pair.
    EXPECT_NEAR(e.rot_median_deg, 0.25, 1e-9);
    EXPECT_NEAR(e.rot_max_deg, 0.5, 1e-9);
    EXPECT_NEAR(e.trans_median_mm, 2.5, 1e-9);
    EXPECT_NEAR(e.trans_max_mm, 5.0, 1e-9);
    // The torso joint j = (0.05, 0.1, 0.8) of the last frame moves by R j + t − j, R = 0.5° about x, t = 5 mm along z.
    const double th = glm::radians(0.5), y = 0.1, z = 0.8;
    const double dy = y * std::cos(th) - z * std::sin(th) - y, dz = y * std::sin(th) + z * std::cos(th) - z + 0.005;
    EXPECT_NEAR(e.actor_max_mm, 1000.0 * std::sqrt(dy * dy + dz * dz), 1e-9);
}

TEST(ReconstructionEval, SeenTrianglesNeedAgreeingValidDepth) {
    Image<uint16_t> sensor(4, 1);
    sensor.pixels = {800, 800, 0, 5000};
    const std::vector<uint32_t> ids = {0, 1, 2, 3};
    const std::vector<float> rendered = {0.81f, 0.83f, 0.8f, 5.0f};
    std::vector<uint8_t> seen(4, 0);
    mark_seen_triangles(ids, rendered, sensor, /*max_depth_m=*/4.0, /*tolerance_m=*/0.02, seen);
    // 0: within 2 cm; 1: 3 cm off; 2: no sensor depth; 3: beyond the depth cut.
    EXPECT_EQ(seen, (std::vector<uint8_t>{1, 0, 0, 0}));
    // An id past the mesh (the raster pass's empty value) is ignored, not written out of range.
    const std::vector<uint32_t> empty = {~0u, ~0u, ~0u, ~0u};
    mark_seen_triangles(empty, rendered, sensor, 4.0, 0.02, seen);
    EXPECT_EQ(seen, (std::vector<uint8_t>{1, 0, 0, 0}));
}

TEST(ReconstructionEval, SurfaceErrorsOfAShiftedPlane) {
    const io::TriangleMesh truth = plane(0.0), reconstruction = plane(0.003);
    std::vector<uint8_t> all(truth.positions.size(), 1), none(truth.positions.size(), 0);
    const SurfaceErrors e = surface_errors(reconstruction, truth, all);
    EXPECT_EQ(e.accuracy.count, reconstruction.positions.size());
    EXPECT_NEAR(e.accuracy.mean, 3.0, 1e-4);  // float positions: 3 mm to ~1e-7 m
    EXPECT_NEAR(e.accuracy.p95, 3.0, 1e-4);
    EXPECT_NEAR(e.completeness.mean, 3.0, 1e-4);
    EXPECT_EQ(e.completeness.count, truth.positions.size());
    // Only the seen truth vertices count toward completeness.
    EXPECT_EQ(surface_errors(reconstruction, truth, none).completeness.count, 0u);
}
