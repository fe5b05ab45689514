// compute/body/pose_fit.h: the chain's inverse kinematics against its forward kinematics
// (deform_reference.h joint_transforms), exactly reachable motions and ones the chain cannot reach.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "compute/body/deform_reference.h"
#include "compute/body/pose_fit.h"
#include "engine/util/rotation.h"

using namespace headon;

namespace {

constexpr size_t torso = 0, neck = 1, head = 2;

// Joints as a studio actor's in its rest camera: torso at the chest, neck and head above (y down).
io::Skeleton skeleton() {
    io::Skeleton s;
    s.rest_positions = {glm::dvec3(0.01, 0.25, 0.83), glm::dvec3(0.0, 0.11, 0.82), glm::dvec3(0.005, 0.02, 0.80)};
    return s;
}

glm::dvec3 random_rotation(std::mt19937& rng, double max_angle) {
    std::normal_distribution<double> n;
    std::uniform_real_distribution<double> a(0.0, max_angle);
    return glm::normalize(glm::dvec3(n(rng), n(rng), n(rng))) * a(rng);
}

glm::dmat4 translation(const glm::dvec3& t) {
    glm::dmat4 m(1.0);
    m[3] = glm::dvec4(t, 1.0);
    return m;
}

double rotation_error_rad(const glm::dmat4& a, const glm::dmat4& b) {
    return rotation_angle_rad(glm::transpose(glm::dmat3(a)) * glm::dmat3(b));
}

// The objective fit_pose minimises, for a pose whose neck and head rotations multiply to the relative rotation.
double objective(const io::Skeleton& s, const body::RigPose& pose, const glm::dmat4& head_motion, double twist_weight) {
    const auto g = body::reference::joint_transforms(s, pose);
    const glm::dvec3 r = glm::dvec3(g[head][3]) - glm::dvec3(head_motion[3]);
    const glm::dmat3 relative = body::rotation_from_vector(pose.rotations[neck]) * body::rotation_from_vector(pose.rotations[head]);
    const glm::dmat3 half = body::rotation_from_vector(0.5 * body::rotation_vector(relative));
    const glm::dvec3 delta = body::rotation_vector(body::rotation_from_vector(pose.rotations[neck]) * glm::transpose(half));
    const glm::dvec3 d = s.rest_positions[head] - s.rest_positions[neck];
    return glm::dot(r, r) + twist_weight * glm::dot(d, d) * glm::dot(delta, delta);
}

}  // namespace

TEST(PoseFit, AxisAngleRoundTripsUpToHalfATurn) {
    std::mt19937 rng(7);
    for (int i = 0; i < 200; ++i) {
        const glm::dvec3 r = random_rotation(rng, std::numbers::pi - 1e-6);
        EXPECT_LT(glm::length(body::rotation_vector(body::rotation_from_vector(r)) - r), 1e-12) << i;
    }
    // Past π the same rotation comes back the short way round.
    const glm::dvec3 axis = glm::normalize(glm::dvec3(1, 2, -1));
    const glm::dvec3 back = body::rotation_vector(body::rotation_from_vector(axis * 4.0));
    EXPECT_NEAR(glm::length(back), 2 * std::numbers::pi - 4.0, 1e-12);
    EXPECT_NEAR(glm::dot(glm::normalize(back), -axis), 1.0, 1e-12);
}

TEST(PoseFit, TheRestIsTheIdentityPose) {
    const body::PoseFit fit = body::fit_pose(skeleton(), glm::dmat4(1.0), glm::dmat4(1.0));
    for (const glm::dvec3& r : fit.pose.rotations) EXPECT_EQ(glm::length(r), 0.0);
    EXPECT_EQ(fit.pose.root, glm::dmat4(1.0));
    EXPECT_EQ(fit.head_residual_m, 0.0);
}

TEST(PoseFit, RecoversWhatTheForwardKinematicsMade) {
    const io::Skeleton s = skeleton();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> shift(-0.2, 0.2);
    for (int i = 0; i < 100; ++i) {
        body::RigPose pose;
        pose.rotations[torso] = random_rotation(rng, 1.6);  // the swivel chair turns ±90°
        pose.rotations[neck] = random_rotation(rng, 0.6);   // any split, not only the even one
        pose.rotations[head] = random_rotation(rng, 0.6);
        pose.root = translation(glm::dvec3(shift(rng), shift(rng), shift(rng)));
        const auto g = body::reference::joint_transforms(s, pose);
        const body::PoseFit fit = body::fit_pose(s, g[torso], g[head]);
        const auto back = body::reference::joint_transforms(s, fit.pose);
        EXPECT_LT(glm::length(glm::dvec3(back[torso][3]) - glm::dvec3(g[torso][3])), 1e-9) << i;
        EXPECT_LT(rotation_error_rad(back[torso], g[torso]), 1e-9) << i;
        EXPECT_LT(glm::length(glm::dvec3(back[head][3]) - glm::dvec3(g[head][3])), 1e-6) << i;
        EXPECT_LT(rotation_error_rad(back[head], g[head]), 1e-6) << i;
        EXPECT_LT(fit.head_residual_m, 1e-6) << i;
        EXPECT_EQ(glm::dmat3(fit.pose.root), glm::dmat3(1.0)) << i;  // a pure translation
        for (const glm::dvec3& r : fit.pose.rotations) EXPECT_LE(glm::length(r), std::numbers::pi + 1e-12);
    }
}

TEST(PoseFit, TheEvenSplitDecidesTheTwistTheHeadPositionCannotSee) {
    // A pose made with the even split and a head motion it reaches: the fit returns that very split.
    const io::Skeleton s = skeleton();
    body::RigPose pose;
    pose.rotations[torso] = glm::dvec3(0.0, 0.7, 0.1);
    pose.rotations[neck] = pose.rotations[head] = glm::dvec3(0.15, -0.2, 0.05);
    const auto g = body::reference::joint_transforms(s, pose);
    const body::PoseFit fit = body::fit_pose(s, g[torso], g[head]);
    EXPECT_LT(glm::length(fit.pose.rotations[neck] - pose.rotations[neck]), 1e-9);
    EXPECT_LT(glm::length(fit.pose.rotations[head] - pose.rotations[head]), 1e-9);
}

TEST(PoseFit, AnUnreachableHeadGetsTheLeastSquaresAnswer) {
    const io::Skeleton s = skeleton();
    const glm::dvec3 d = s.rest_positions[head] - s.rest_positions[neck];
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> off(-0.03, 0.03);
    const body::PoseFitOptions options;
    for (int i = 0; i < 20; ++i) {
        body::RigPose made;
        made.rotations[torso] = random_rotation(rng, 1.0);
        made.rotations[neck] = random_rotation(rng, 0.5);
        made.rotations[head] = random_rotation(rng, 0.5);
        const auto g = body::reference::joint_transforms(s, made);
        // Move the wanted head off the sphere the neck can reach: stretched or shrunk along the
        // bone by up to 3 cm, and sideways too (the sideways part the neck can follow).
        const glm::dvec3 bone = glm::dmat3(g[neck]) * d;
        const glm::dvec3 side = glm::normalize(glm::cross(bone, glm::dvec3(1, 0, 0)));
        const double along = off(rng);
        glm::dmat4 wanted = g[head];
        wanted[3] += glm::dvec4(glm::normalize(bone) * along + side * off(rng), 0.0);
        const body::PoseFit fit = body::fit_pose(s, g[torso], wanted, options);

        // The reachable head positions are a sphere of radius |d| about the (fixed) neck joint's
        // image (G_torso c_neck): the least-squares residual is the wanted point's distance to that sphere.
        const glm::dvec3 centre = glm::dvec3(g[torso] * glm::dvec4(s.rest_positions[neck], 1.0));
        const glm::dvec3 wanted_joint = glm::dvec3(wanted * glm::dvec4(s.rest_positions[head], 1.0));
        const double sphere_distance = std::abs(glm::length(wanted_joint - centre) - glm::length(d));
        EXPECT_NEAR(fit.head_residual_m, sphere_distance, 1e-7) << i;
        EXPECT_GT(fit.head_residual_m, 1e-5) << i;  // it really is unreachable (|along| > 0.3 mm in all 20)

        const auto back = body::reference::joint_transforms(s, fit.pose);
        EXPECT_LT(rotation_error_rad(back[head], wanted), 1e-9) << i;  // the rotation is still exact

        // No perturbation of the neck (the head taking the rest of the relative rotation) does better.
        const double best = objective(s, fit.pose, wanted, options.twist_weight);
        const glm::dmat3 relative = glm::transpose(glm::dmat3(g[torso])) * glm::dmat3(wanted);
        for (int k = 0; k < 60; ++k) {
            const double scale = k < 30 ? 1e-3 : 1e-5;
            body::RigPose other = fit.pose;
            const glm::dmat3 n = body::rotation_from_vector(random_rotation(rng, scale)) * body::rotation_from_vector(fit.pose.rotations[neck]);
            other.rotations[neck] = body::rotation_vector(n);
            other.rotations[head] = body::rotation_vector(glm::transpose(n) * relative);
            EXPECT_GE(objective(s, other, wanted, options.twist_weight), best - 1e-15) << i << " " << k;
        }
    }
}

TEST(PoseFit, AHeadBehindTheBoneIsStillReachedFromTheOtherSide) {
    // The wanted head straight opposite the even split's bone (the Gauss–Newton start would be a
    // saddle): the answer flips the bone over and reaches it.
    const io::Skeleton s = skeleton();
    const glm::dvec3 c_neck = s.rest_positions[neck], d = s.rest_positions[head] - c_neck;
    glm::dmat4 wanted(1.0);
    wanted[3] = glm::dvec4(-2.0 * d, 0.0);  // moves the head joint to c_neck − d
    // Without the twist term the aim is the answer; with it the head gives way by about
    // twist_weight · |d| · the angle from the even split (π here): 0.28 µm for this 9 cm bone.
    EXPECT_LT(body::fit_pose(s, glm::dmat4(1.0), wanted, {.twist_weight = 0.0}).head_residual_m, 1e-12);
    const body::PoseFit fit = body::fit_pose(s, glm::dmat4(1.0), wanted);
    EXPECT_LT(fit.head_residual_m, 1.1e-6 * glm::length(d) * std::numbers::pi);
    EXPECT_GT(fit.head_residual_m, 0.9e-6 * glm::length(d) * std::numbers::pi);  // the pull is the one stated
}

TEST(PoseFit, AZeroLengthBoneKeepsTheEvenSplit) {
    io::Skeleton s = skeleton();
    s.rest_positions[head] = s.rest_positions[neck];
    const glm::dvec3 rel(0.2, -0.4, 0.1);
    glm::dmat4 wanted(body::rotation_from_vector(rel));
    wanted[3] = glm::dvec4(s.rest_positions[neck] - glm::dmat3(wanted) * s.rest_positions[neck], 1.0);
    const body::PoseFit fit = body::fit_pose(s, glm::dmat4(1.0), wanted);
    EXPECT_LT(glm::length(fit.pose.rotations[neck] - 0.5 * rel), 1e-12);
    EXPECT_LT(glm::length(fit.pose.rotations[head] - 0.5 * rel), 1e-12);
    EXPECT_LT(fit.head_residual_m, 1e-12);
}
