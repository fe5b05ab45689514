// Reenactment on the CPU: the motion transfer's rules (motion_transfer.h) on a synthetic skeleton,
// the one-frame smoothing (pose_smoothing.h), the mouth warp's geometry and reference.
#include <gtest/gtest.h>

#include <cmath>

#include "compute/body/pose_fit.h"
#include "compute/reenact/motion_transfer.h"
#include "compute/reenact/mouth_warp.h"
#include "compute/reenact/pose_smoothing.h"

using namespace headon;

namespace {

glm::dmat4 rigid(const glm::dvec3& axis_angle, const glm::dvec3& t) {
    glm::dmat4 m(body::rotation_from_vector(axis_angle));
    m[3] = glm::dvec4(t, 1.0);
    return m;
}

// A rig with a skeleton, a face fit and one keyframe: what MotionTransfer reads.
io::RigBundle make_rig(const glm::dmat4& frontal_torso, const glm::dmat4& frontal_head) {
    io::RigBundle rig;
    rig.dir = "/nowhere/rig";
    rig.mesh.skeleton.rest_positions = {glm::dvec3(0, 0.25, 1.0), glm::dvec3(0, 0.1, 1.0), glm::dvec3(0, 0.02, 1.0)};
    const glm::dmat4 face = rigid({0, 0, 0}, {0, -0.05, 0.95});
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({face[0][r], face[1][r], face[2][r], face[3][r]});
    rig.info["stages"]["face_fit"] = {{"model_to_proxy", rows}, {"frontal_frame", 3}};
    io::RigKeyframe k;
    k.frame = 3;
    k.camera_from_part = {frontal_torso, frontal_torso, frontal_head};
    rig.keyframes = {k};
    return rig;
}

double angle_deg(const glm::dmat3& r) { return glm::degrees(glm::length(body::rotation_vector(r))); }

}  // namespace

TEST(MotionTransfer, TheTargetTurnsAsTheSourceTurnsFromItsOwnFrontalPose) {
    const glm::dmat4 frontal_torso = rigid({0, 0.1, 0}, {0.02, 0, 0.1}), frontal_head = frontal_torso;
    const io::RigBundle rig = make_rig(frontal_torso, frontal_head);
    auto transfer = reenact::MotionTransfer::create(rig, reenact::TransferReference::target_frontal);
    ASSERT_TRUE(transfer) << transfer.error().reason;
    // The source's reference frame: anywhere. The target stands at its frontal keyframe.
    const glm::dmat4 h0 = rigid({0.05, -0.2, 0.02}, {0.1, 0.0, 0.8});
    reenact::SourceMotion s{.face_tracked = true, .head_to_camera = h0, .expression = std::vector<double>(53, 0.25)};
    reenact::TransferredPose p = transfer->next(s);
    EXPECT_TRUE(p.referenced);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(p.head_motion[c][r], frontal_head[c][r], 1e-12);
    EXPECT_EQ(p.pose.expression.size(), 53u);
    // The source turns its head 20° about y: the target's head turns 20° the same way.
    const glm::dmat4 turn = rigid({0, glm::radians(20.0), 0}, {0, 0, 0});
    s.head_to_camera = turn * h0;
    p = transfer->next(s);
    const glm::dmat3 relative = glm::dmat3(p.head_motion) * glm::transpose(glm::dmat3(frontal_head));
    EXPECT_NEAR(angle_deg(relative), 20.0, 1e-9);
    EXPECT_NEAR(angle_deg(relative * glm::transpose(glm::dmat3(turn))), 0.0, 1e-9);
    // The torso has not moved (no torso pose yet): it stays at its reference.
    EXPECT_NEAR(angle_deg(glm::dmat3(p.torso_motion) * glm::transpose(glm::dmat3(frontal_torso))), 0.0, 1e-9);
    // A lost face keeps the last motion.
    const glm::dmat4 last = p.head_motion;
    s.face_tracked = false;
    s.head_to_camera = glm::dmat4(1.0);
    p = transfer->next(s);
    EXPECT_NEAR(glm::length(glm::dvec3(p.head_motion[3] - last[3])), 0.0, 1e-12);
}

TEST(MotionTransfer, SourceAlignedPlacesTheTargetFaceOnTheSourceHead) {
    const io::RigBundle rig = make_rig(glm::dmat4(1.0), glm::dmat4(1.0));
    auto transfer = reenact::MotionTransfer::create(rig, reenact::TransferReference::source_aligned);
    ASSERT_TRUE(transfer) << transfer.error().reason;
    const glm::dmat4 face = rigid({0, 0, 0}, {0, -0.05, 0.95});
    for (const glm::dmat4& h : {rigid({0.05, -0.2, 0.02}, {0.1, 0.0, 0.8}), rigid({0.1, 0.1, -0.05}, {0.12, 0.01, 0.82})}) {
        const reenact::TransferredPose p = transfer->next({.face_tracked = true, .head_to_camera = h});
        const glm::dmat4 want = h * glm::inverse(face);  // M_head = H(f) F⁻¹
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) EXPECT_NEAR(p.head_motion[c][r], want[c][r], 1e-9);
    }
}

TEST(MotionTransfer, TogglesKeepThePartsAtTheirReference) {
    const glm::dmat4 frontal = rigid({0, 0.1, 0}, {0.02, 0, 0.1});
    const io::RigBundle rig = make_rig(frontal, frontal);
    auto transfer = reenact::MotionTransfer::create(rig, reenact::TransferReference::target_frontal,
                                                    {.torso = false, .head = false, .expression = false});
    ASSERT_TRUE(transfer);
    const glm::dmat4 h0 = rigid({0, 0, 0}, {0, 0, 0.8});
    transfer->next({.face_tracked = true, .head_to_camera = h0, .expression = std::vector<double>(53, 0.5)});
    const reenact::TransferredPose p = transfer->next({.face_tracked = true,
                                                      .head_to_camera = rigid({0.3, 0.2, 0}, {0, 0, 0.8}),
                                                      .torso_from_rest = rigid({0, 0.2, 0}, {0, 0, 0}),
                                                      .expression = std::vector<double>(53, 0.5)});
    EXPECT_NEAR(angle_deg(glm::dmat3(p.head_motion) * glm::transpose(glm::dmat3(frontal))), 0.0, 1e-9);
    EXPECT_NEAR(angle_deg(glm::dmat3(p.torso_motion) * glm::transpose(glm::dmat3(frontal))), 0.0, 1e-9);
    EXPECT_TRUE(p.pose.expression.empty());
}

TEST(MotionTransfer, ARigWithoutAFaceFitIsRefusedNamingRigJson) {
    io::RigBundle rig = make_rig(glm::dmat4(1.0), glm::dmat4(1.0));
    rig.info = nlohmann::json::object();
    auto transfer = reenact::MotionTransfer::create(rig, reenact::TransferReference::target_frontal);
    ASSERT_FALSE(transfer);
    EXPECT_NE(transfer.error().reason.find("rig.json"), std::string::npos);
    EXPECT_NE(transfer.error().reason.find("face_fit"), std::string::npos);
}

TEST(PoseSmoother, OneFrameLateAndAQuarterHalfQuarterBlend) {
    reenact::PoseSmoother smoother;
    std::vector<vbr::FrameParams> out;
    for (int f = 0; f < 4; ++f) {
        vbr::FrameParams p;
        p.frame = size_t(f);
        p.pose.rotations[2] = glm::dvec3(0, 0.1 * f * f, 0);  // 0, 0.1, 0.4, 0.9
        p.pose.expression = {double(f) / 4.0};
        p.gaze_class = f;
        if (auto ready = smoother.push(p)) out.push_back(*ready);
        EXPECT_EQ(out.size(), size_t(f));  // frame f − 1 goes out with frame f
    }
    if (auto last = smoother.finish()) out.push_back(*last);
    ASSERT_EQ(out.size(), 4u);
    EXPECT_FALSE(smoother.finish().has_value());
    EXPECT_NEAR(out[0].pose.rotations[2].y, 0.75 * 0.0 + 0.25 * 0.1, 1e-12);
    EXPECT_NEAR(out[1].pose.rotations[2].y, 0.25 * 0.0 + 0.5 * 0.1 + 0.25 * 0.4, 1e-12);
    EXPECT_NEAR(out[2].pose.rotations[2].y, 0.25 * 0.1 + 0.5 * 0.4 + 0.25 * 0.9, 1e-12);
    EXPECT_NEAR(out[3].pose.rotations[2].y, 0.25 * 0.4 + 0.75 * 0.9, 1e-12);
    EXPECT_NEAR(out[1].pose.expression[0], 0.25 * 0.0 + 0.5 * 0.25 + 0.25 * 0.5, 1e-12);
    for (int f = 0; f < 4; ++f) {
        EXPECT_EQ(out[size_t(f)].frame, size_t(f));
        EXPECT_EQ(out[size_t(f)].gaze_class, f);  // a class is not averaged
    }
}

TEST(MouthWarp, AClosedMouthIsNotWarped) {
    reenact::LipPolygon closed{{{30, 30}, {38, 30}, {48, 30}, {58, 30}, {66, 30}, {58, 30.5}, {48, 30.5}, {38, 30.5}}};
    EXPECT_FALSE(reenact::mouth_warp_geometry(closed, closed, 96, 64, 96, 64).has_value());
}

TEST(MouthWarp, TheReferenceOfAnIdentityFanCopiesTheSource) {
    const int w = 80, h = 60;
    std::vector<uint32_t> source(size_t(w) * h);
    for (size_t i = 0; i < source.size(); ++i) source[i] = uint32_t(i * 2654435761u) & 0x00FFFFFFu;
    reenact::LipPolygon lips{{{20, 30}, {28, 24}, {38, 23}, {48, 24}, {56, 30}, {48, 37}, {38, 38}, {28, 37}}};
    const auto push = reenact::mouth_warp_geometry(lips, lips, w, h, w, h);
    ASSERT_TRUE(push.has_value());
    const std::vector<uint32_t> out = reenact::reference::mouth_warp(source, *push);
    size_t inside = 0;
    for (size_t i = 0; i < out.size(); ++i)
        if (out[i] >> 24) {
            ++inside;
            EXPECT_EQ(out[i] & 0x00FFFFFFu, source[i]);
        }
    EXPECT_GT(inside, 300u);
    // The region lies inside the enlarged polygon's box only.
    EXPECT_EQ(out[0], 0u);
}

// Face vertices skinned partly to the neck (as the heat-diffusion weights give near the jaw) turn
// less than the head joint; the transfer corrects the joint's goal so the face itself turns as asked.
TEST(MotionTransfer, TheSkinnedFaceTurnsByTheWholeHeadMotion) {
    const glm::dmat4 frontal(1.0);
    io::RigBundle rig = make_rig(frontal, frontal);
    std::vector<float> face_mask;
    for (int i = 0; i < 60; ++i) {
        const double a = 0.1 * i;
        rig.mesh.proxy.positions.emplace_back(0.05 * std::cos(a), -0.02 + 0.003 * (i % 7), 0.9 + 0.05 * std::sin(a));
        rig.mesh.skin.emplace_back(0.0f, 0.3f, 0.7f);
        face_mask.push_back(1.0f);
    }
    rig.mesh.masks["face"] = face_mask;
    auto transfer = reenact::MotionTransfer::create(rig, reenact::TransferReference::target_frontal);
    ASSERT_TRUE(transfer);
    const glm::dmat4 h0 = rigid({0, 0, 0}, {0, 0, 0.8});
    transfer->next({.face_tracked = true, .head_to_camera = h0});
    const reenact::TransferredPose p =
        transfer->next({.face_tracked = true, .head_to_camera = rigid({0.05, glm::radians(20.0), 0}, {0, 0, 0}) * h0});
    EXPECT_LT(p.face_turn_error_deg, 0.1);
    // Without the correction the face would be ~0.3 · (the neck's share) short of the 20°.
    const auto joints = body::reference::joint_transforms(rig.mesh.skeleton, p.pose);
    const double head_joint_turn = angle_deg(glm::dmat3(joints[2]) * glm::transpose(glm::dmat3(frontal)));
    EXPECT_GT(head_joint_turn, 20.5);  // the joint over-turns so the blended face lands on 20°
}

// An RGB-only source's head distance is not to be trusted: with head_translation off the target's
// head turns as the source's does but stays where its torso carries it.
TEST(MotionTransfer, WithoutHeadTranslationTheHeadTurnsInPlace) {
    const glm::dmat4 frontal = rigid({0, 0.1, 0}, {0.02, 0, 0.1});
    const io::RigBundle rig = make_rig(frontal, frontal);
    for (bool moves : {true, false}) {
        auto transfer = reenact::MotionTransfer::create(rig, reenact::TransferReference::target_frontal,
                                                        {.head_translation = moves});
        ASSERT_TRUE(transfer);
        const glm::dmat4 h0 = rigid({0, 0, 0}, {0, 0, 0.8});
        transfer->next({.face_tracked = true, .head_to_camera = h0});
        // 10° about y and 5 cm nearer the camera.
        const reenact::TransferredPose p =
            transfer->next({.face_tracked = true, .head_to_camera = rigid({0, glm::radians(10.0), 0}, {0, 0, -0.05}) * h0});
        EXPECT_NEAR(angle_deg(glm::dmat3(p.head_motion) * glm::transpose(glm::dmat3(frontal))), 10.0, 1e-9);
        const glm::dvec3 pivot(frontal * glm::dvec4(rig.mesh.skeleton.rest_positions[2], 1.0));
        const glm::dvec3 moved(p.head_motion * glm::dvec4(rig.mesh.skeleton.rest_positions[2], 1.0));
        if (moves) EXPECT_GT(glm::length(moved - pivot), 0.04);
        else EXPECT_NEAR(glm::length(moved - pivot), 0.0, 1e-12);
    }
}
