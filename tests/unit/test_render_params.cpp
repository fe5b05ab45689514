// compute/vbr: the render parameter file (render_params.h: round trip, every refusal naming the file
// and line, atomic writes) and the studio's ground truth → parameters (groundtruth_params.h) on a
// sequence built in memory from the chain's own forward kinematics.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "compute/body/deform_reference.h"
#include "compute/body/pose_fit.h"
#include "compute/vbr/groundtruth_params.h"
#include "compute/vbr/render_params.h"
#include "engine/io/sequence_json.h"
#include "engine/util/rotation.h"
#include "temp_dir.h"

using namespace headon;

namespace {

constexpr size_t k_weights = 53;
constexpr int k_classes = 16;

vbr::FrameParams frame(size_t index, double phase) {
    vbr::FrameParams p;
    p.frame = index;
    p.timestamp_us = int64_t(index) * 33333;
    for (size_t t = 0; t < k_weights; ++t) p.pose.expression.push_back(0.5 + 0.5 * std::sin(phase + double(t)));
    p.pose.rotations = {glm::dvec3(0.1, -1.2 * phase, 0.01), glm::dvec3(0.05, 0.1, -0.02 * phase), glm::dvec3(-0.3, 0.2, 1.0 / 3.0)};
    p.pose.root[3] = glm::dvec4(0.01 * phase, -0.002, 1e-7, 1.0);
    return p;
}

// One valid line, to be broken one field at a time.
const std::string k_good_line_head = R"({"frame": 4, "timestamp_us": 133332, "expression": [)";
std::string edit(std::string line, const std::string& from, const std::string& to) {
    const size_t at = line.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? line : line.replace(at, from.size(), to);
}

std::string good_line(const std::string& replace_from = "", const std::string& replace_to = "") {
    std::string weights;
    for (size_t t = 0; t < k_weights; ++t) weights += (t ? ", " : "") + std::string(t == 7 ? "1.0000005" : "0.25");
    std::string line = k_good_line_head + weights +
                       R"(], "torso": {"rotation": [0, 0.5, 0], "translation_m": [0.01, 0, -0.02]}, )"
                       R"("neck": {"rotation": [0.1, 0, 0]}, "head": {"rotation": [0, 0, 0.2]}, "gaze": {"class": 3}, "tracker": "x"})";
    return replace_from.empty() ? line : edit(line, replace_from, replace_to);
}

// Reads a file of the given lines and returns the error (empty if it read).
std::string read_error(const test::TempDir& dir, const std::string& text) {
    const auto path = dir.path() / "params.jsonl";
    test::write_text(path, text);
    auto r = vbr::read_render_params(path, k_weights, k_classes);
    return r ? "" : r.error().reason;
}

}  // namespace

TEST(RenderParams, WriteThenReadGivesTheSameFramesExactly) {
    const test::TempDir dir;
    std::vector<vbr::FrameParams> frames{frame(0, 0.0), frame(1, 0.3), frame(5, 1.1)};
    frames[1].gaze_class = 15;
    frames[2].eyes_closed = true;
    const auto path = dir.path() / "p.jsonl";
    ASSERT_TRUE(vbr::write_render_params(path, frames).ok());
    const std::string text = test::read_text(path);
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
    EXPECT_EQ(text.rfind(R"({"frame":0,"timestamp_us":0,"expression":[)", 0), 0u) << text.substr(0, 80);
    EXPECT_EQ(text.find(".tmp"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "p.jsonl.tmp"));
    auto back = vbr::read_render_params(path, k_weights, k_classes);
    ASSERT_TRUE(back.ok()) << back.error().reason;
    ASSERT_EQ(back->size(), frames.size());
    for (size_t i = 0; i < frames.size(); ++i) {
        const vbr::FrameParams& a = frames[i];
        const vbr::FrameParams& b = (*back)[i];
        EXPECT_EQ(a.frame, b.frame);
        EXPECT_EQ(a.timestamp_us, b.timestamp_us);
        EXPECT_EQ(a.pose.expression, b.pose.expression);  // shortest round-trip numbers: bit for bit
        EXPECT_EQ(a.pose.rotations, b.pose.rotations);
        EXPECT_EQ(a.pose.root, b.pose.root);
        EXPECT_EQ(a.gaze_class, b.gaze_class);
        EXPECT_EQ(a.eyes_closed, b.eyes_closed);
    }
}

TEST(RenderParams, ReadsTheDocumentedLineAndMapsItOntoTheRigPose) {
    const test::TempDir dir;
    const auto path = dir.path() / "p.jsonl";
    test::write_text(path, "\n" + good_line() + "\n\n");  // blank lines are skipped
    auto r = vbr::read_render_params(path, k_weights, k_classes);
    ASSERT_TRUE(r.ok()) << r.error().reason;
    ASSERT_EQ(r->size(), 1u);
    const vbr::FrameParams& p = r->front();
    EXPECT_EQ(p.frame, 4u);
    EXPECT_EQ(p.timestamp_us, 133332);
    EXPECT_EQ(p.pose.rotations[0], glm::dvec3(0, 0.5, 0));
    EXPECT_EQ(p.pose.rotations[1], glm::dvec3(0.1, 0, 0));
    EXPECT_EQ(p.pose.rotations[2], glm::dvec3(0, 0, 0.2));
    glm::dmat4 root(1.0);
    root[3] = glm::dvec4(0.01, 0, -0.02, 1);
    EXPECT_EQ(p.pose.root, root);
    EXPECT_EQ(p.pose.expression[7], 1.0);  // within the slack: clamped
    EXPECT_EQ(p.pose.expression[0], 0.25);
    EXPECT_EQ(p.gaze_class, 3);
    EXPECT_FALSE(p.eyes_closed);
    // Without gaze: −1, eyes as retrieved; closed eyes.
    test::write_text(path, good_line(R"("gaze": {"class": 3}, )", "") + "\n" +
                               edit(good_line(R"({"class": 3})", R"({"closed": true})"), R"("frame": 4)", R"("frame": 5)"));
    r = vbr::read_render_params(path, k_weights, k_classes);
    ASSERT_TRUE(r.ok()) << r.error().reason;
    EXPECT_EQ((*r)[0].gaze_class, -1);
    EXPECT_FALSE((*r)[0].eyes_closed);
    EXPECT_EQ((*r)[1].gaze_class, -1);
    EXPECT_TRUE((*r)[1].eyes_closed);
}

TEST(RenderParams, EveryRefusalNamesTheFileAndTheLine) {
    const test::TempDir dir;
    const std::string ok = good_line() + "\n";
    const std::string next = good_line(R"("frame": 4)", R"("frame": 9)") + "\n";
    struct Case {
        std::string text, expect;
    };
    const std::vector<Case> cases{
        {ok + next.substr(0, 60) + "\n", "line 2: not JSON"},                     // truncated
        {ok + "[1, 2]\n", "line 2: is an array, not a JSON object"},
        {good_line(R"("neck": {"rotation": [0.1, 0, 0]}, )", "") + "\n", "line 1: 'neck' is missing"},
        {good_line(R"("rotation": [0, 0, 0.2])", R"("angles": [0, 0, 0.2])") + "\n", "line 1: 'head.rotation' is missing"},
        {good_line(R"("timestamp_us": 133332, )", "") + "\n", "'timestamp_us' is missing"},
        {good_line(R"("frame": 4)", R"("frame": "4")") + "\n", "line 1: 'frame' is not a non-negative integer"},
        {good_line(R"("frame": 4)", R"("frame": -4)") + "\n", "'frame' is not a non-negative integer"},
        {good_line(R"("timestamp_us": 133332)", R"("timestamp_us": 1.5)") + "\n", "'timestamp_us' is not an integer"},
        {good_line(R"("translation_m": [0.01, 0, -0.02])", R"("translation_m": [0.01, 0])") + "\n",
         "'torso.translation_m' is an array of 2 values, not 3 numbers"},
        {good_line(R"("rotation": [0.1, 0, 0])", R"("rotation": [0.1, "0", 0])") + "\n", "'neck.rotation[1]' is a string, not a number"},
        {good_line("[0, 0.5, 0]", "[0, 3.2, 0]") + "\n", "'torso.rotation' turns by 3.2"},
        // JSON holds no NaN or infinity: a number too large for a double is refused by the parser.
        {good_line("[0, 0.5, 0]", "[0, 1e999, 0]") + "\n", "line 1: not JSON ([json.exception.out_of_range.406] number overflow"},
        {good_line("0.25, ", "0.25, 0.25, ") + "\n", "line 1: 'expression' has 54 weights, the rig 53"},
        {good_line("0.25, ", "1.1, ") + "\n", "'expression[0]' is 1.1"},
        {good_line("0.25, ", "-0.01, ") + "\n", "'expression[0]' is -0.01"},
        {good_line("0.25, ", "null, ") + "\n", "'expression[0]' is null, not a number"},
        {good_line(R"("expression": [)", R"("expression": 5, "x": [)") + "\n", "'expression' is a number, not an array"},
        {ok + ok, "line 2: frame 4 is not greater than the previous line's 4"},
        {next + "\n" + ok, "line 3: frame 4 is not greater than the previous line's 9"},
        {good_line(R"({"class": 3})", R"({"class": 16})") + "\n", "'gaze.class' is 16, the rig's classes are 0 … 15"},
        {good_line(R"({"class": 3})", R"({"class": -1})") + "\n", "'gaze.class' is -1"},
        {good_line(R"({"class": 3})", R"({"class": 2.5})") + "\n", "'gaze.class' is a number, not an integer"},
        {good_line(R"({"class": 3})", R"({"closed": 1})") + "\n", "'gaze.closed' is a number, not true or false"},
        {good_line(R"({"class": 3})", R"({"class": 3, "closed": true})") + "\n", "'gaze' is both closed and of class 3"},
        {good_line(R"({"class": 3})", "3") + "\n", "'gaze' is a number, not an object"},
        {good_line(R"("torso": {)", R"("torso": 1, "x": {)") + "\n", "'torso' is a number, not an object"},
        {"", "hold no frame (an empty file)"},
        {"\n  \n", "hold no frame (an empty file)"},
    };
    for (const Case& c : cases) {
        const std::string error = read_error(dir, c.text);
        EXPECT_NE(error.find(c.expect), std::string::npos) << "wanted '" << c.expect << "', got '" << error << "'";
        EXPECT_NE(error.find("params.jsonl"), std::string::npos) << error;
    }
    auto missing = vbr::read_render_params(dir.path() / "none.jsonl", k_weights, k_classes);
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().reason.find("none.jsonl' do not exist"), std::string::npos) << missing.error().reason;
}

TEST(RenderParams, TheWriterRefusesWhatTheFormatCannotHoldAndLeavesNothing) {
    const test::TempDir dir;
    const auto path = dir.path() / "p.jsonl";
    test::write_text(path, "old\n");
    const auto refused = [&](std::vector<vbr::FrameParams> frames, const std::string& expect) {
        auto w = vbr::write_render_params(path, frames);
        ASSERT_FALSE(w.ok()) << expect;
        EXPECT_NE(w.error().reason.find(expect), std::string::npos) << w.error().reason;
        EXPECT_EQ(test::read_text(path), "old\n");  // the old file untouched
        EXPECT_FALSE(std::filesystem::exists(dir.path() / "p.jsonl.tmp"));
    };
    refused({}, "no frames to write");
    vbr::FrameParams rotated = frame(0, 0.2);
    rotated.pose.root = glm::dmat4(body::rotation_from_vector(glm::dvec3(0, 0.1, 0)));
    refused({rotated}, "frame 0 has a root that is not a pure translation");
    refused({frame(3, 0), frame(3, 0.1)}, "frame 3 is not after the previous frame, 3");
    vbr::FrameParams both = frame(0, 0);
    both.gaze_class = 2;
    both.eyes_closed = true;
    refused({both}, "both a gaze class and closed eyes");
    vbr::FrameParams far = frame(0, 0);
    far.pose.rotations[1] = glm::dvec3(0, 0, 3.5);
    refused({far}, "has a neck rotation of more than π");
    vbr::FrameParams heavy = frame(0, 0);
    heavy.pose.expression[3] = 1.5;
    refused({heavy}, "expression weight outside [0, 1]");
    vbr::FrameParams none = frame(0, 0);
    none.pose.expression.clear();
    refused({none}, "no expression weights");
}

namespace {

// The studio's joints and a frame's truth made by the rig's own forward kinematics, so the
// parameters that produced it are the answer.
io::Skeleton studio_skeleton() {
    io::Skeleton s;
    s.rest_positions = {glm::dvec3(0.0, 0.255, 0.82), glm::dvec3(0.0, 0.12, 0.82), glm::dvec3(0.02, 0.03, 0.81)};
    return s;
}

glm::dmat4 rows_rigid(const glm::dvec3& axis_angle, const glm::dvec3& t) {
    glm::dmat4 m(body::rotation_from_vector(axis_angle));
    m[3] = glm::dvec4(t, 1.0);
    return m;
}

io::FrameGroundTruth truth(const glm::dmat4& head_to_camera, const glm::dmat4& torso_to_camera, double weight) {
    io::FrameGroundTruth gt;
    gt.head_pose = io::HeadPose{};
    gt.head_pose->camera = "depth";
    gt.head_pose->head_to_camera = head_to_camera;
    gt.extra["torso_pose"] = {{"camera", "depth"}, {"torso_to_camera", io::rigid_rows_json(torso_to_camera)}};
    gt.extra["expression"] = std::vector<double>(k_weights, weight);
    gt.extra["gaze"] = {{"closed", false}, {"yaw_deg", 0.0}, {"pitch_deg", 0.0}};
    return gt;
}

struct StudioSequence {
    io::Sequence seq;
    glm::dmat4 rest_head, rest_torso;
    std::vector<body::RigPose> poses;  // what made each frame
};

StudioSequence studio_sequence() {
    StudioSequence s;
    s.seq.dir = "/studio/perf";
    s.seq.groundtruth_file = io::kGroundTruthJson;
    // Body frame 0's truth: turned −90° about y, as the swivel chair starts.
    s.rest_head = rows_rigid(glm::dvec3(0, -std::numbers::pi / 2, 0), glm::dvec3(0.02, -0.045, 0.82));
    s.rest_torso = rows_rigid(glm::dvec3(0, -std::numbers::pi / 2, 0), glm::dvec3(0.0, 0.255, 0.82));
    const io::Skeleton skeleton = studio_skeleton();
    for (int i = 0; i < 4; ++i) {
        body::RigPose pose;
        if (i > 0) {
            pose.rotations = {glm::dvec3(0.02 * i, 1.5, -0.01), glm::dvec3(0.05, 0.1 * i, 0.02), glm::dvec3(-0.04 * i, 0.12, 0.03)};
            pose.root[3] = glm::dvec4(0.01 * i, -0.005, 0.02, 1.0);
        }
        const auto g = body::reference::joint_transforms(skeleton, pose);
        s.seq.frames.push_back({int64_t(i) * 33333, std::nullopt, "", ""});
        s.seq.groundtruth.push_back(truth(g[2] * s.rest_head, g[0] * s.rest_torso, 0.1 * i));
        s.poses.push_back(pose);
    }
    return s;
}

}  // namespace

TEST(GroundTruthParams, TheRestFrameIsTheIdentityAndEveryFrameIsRecovered) {
    StudioSequence s = studio_sequence();
    // Frame 0 is the rest itself.
    s.seq.groundtruth[0] = truth(s.rest_head, s.rest_torso, 0.3);
    vbr::GroundTruthParamsReport report;
    auto params = vbr::params_from_groundtruth(s.seq, studio_skeleton(), s.rest_head, s.rest_torso, k_weights, {}, &report);
    ASSERT_TRUE(params.ok()) << params.error().reason;
    ASSERT_EQ(params->size(), 4u);
    const vbr::FrameParams& rest = params->front();
    for (const glm::dvec3& r : rest.pose.rotations) EXPECT_LT(glm::length(r), 1e-12);
    EXPECT_LT(glm::length(glm::dvec3(rest.pose.root[3])), 1e-12);
    EXPECT_EQ(glm::dmat3(rest.pose.root), glm::dmat3(1.0));
    EXPECT_EQ(rest.pose.expression, std::vector<double>(k_weights, 0.3));
    ASSERT_EQ(report.head_residual_m.size(), 4u);
    for (size_t i = 0; i < 4; ++i) {
        const vbr::FrameParams& p = (*params)[i];
        EXPECT_EQ(p.frame, i);
        EXPECT_EQ(p.timestamp_us, int64_t(i) * 33333);
        EXPECT_EQ(p.gaze_class, -1);  // free gaze and no class directions
        EXPECT_FALSE(p.eyes_closed);
        EXPECT_LT(report.head_residual_m[i], 1e-6) << i;
        // The parts move as the truth says (the split between neck and head may differ from the
        // one that made the frame; the joint transforms may not).
        const auto want = body::reference::joint_transforms(studio_skeleton(), s.poses[i]);
        const auto got = body::reference::joint_transforms(studio_skeleton(), p.pose);
        for (size_t j : {size_t(0), size_t(2)}) {
            EXPECT_LT(glm::length(glm::dvec3(got[j][3]) - glm::dvec3(want[j][3])), 1e-6) << i << " " << j;
            EXPECT_LT(rotation_angle_rad(glm::transpose(glm::dmat3(got[j])) * glm::dmat3(want[j])), 1e-6) << i << " " << j;
        }
    }
}

TEST(GroundTruthParams, GazeIsClosedOrTheClassOrTheNearestGivenDirection) {
    StudioSequence s = studio_sequence();
    s.seq.groundtruth[0].extra["gaze"] = {{"closed", true}, {"class", 4}, {"yaw_deg", 0.0}, {"pitch_deg", 0.0}};
    s.seq.groundtruth[1].extra["gaze"] = {{"closed", false}, {"class", 4}, {"yaw_deg", 0.0}, {"pitch_deg", 0.0}};
    s.seq.groundtruth[2].extra["gaze"] = {{"closed", false}, {"yaw_deg", 8.0}, {"pitch_deg", -6.0}};
    s.seq.groundtruth[3].extra.erase("gaze");
    vbr::GroundTruthParamsOptions options;
    for (int k = 0; k < 15; ++k) options.gaze_classes.push_back({k, -20.0 + 10.0 * (k % 5), 10.0 - 10.0 * (k / 5)});
    auto params = vbr::params_from_groundtruth(s.seq, studio_skeleton(), s.rest_head, s.rest_torso, k_weights, options);
    ASSERT_TRUE(params.ok()) << params.error().reason;
    EXPECT_TRUE((*params)[0].eyes_closed);
    EXPECT_EQ((*params)[0].gaze_class, -1);
    EXPECT_EQ((*params)[1].gaze_class, 4);
    EXPECT_EQ((*params)[2].gaze_class, 13);  // (10°, −10°) is the nearest grid point to (8°, −6°)
    EXPECT_EQ((*params)[3].gaze_class, -1);
    EXPECT_FALSE((*params)[3].eyes_closed);
}

TEST(GroundTruthParams, AFrameWithoutAFieldIsNamed) {
    const auto error = [](const StudioSequence& s) {
        auto r = vbr::params_from_groundtruth(s.seq, studio_skeleton(), s.rest_head, s.rest_torso, k_weights);
        return r ? std::string() : r.error().reason;
    };
    const auto expect = [&](const std::function<void(StudioSequence&)>& change, const std::string& what) {
        StudioSequence s = studio_sequence();
        change(s);
        const std::string e = error(s);
        EXPECT_NE(e.find("sequence '/studio/perf': frame 2: " + what), std::string::npos) << e;
    };
    expect([](StudioSequence& s) { s.seq.groundtruth[2].extra.erase("torso_pose"); }, "the ground truth has no 'torso_pose.torso_to_camera'");
    expect([](StudioSequence& s) { s.seq.groundtruth[2].head_pose.reset(); }, "the ground truth has no 'head_pose.head_to_camera'");
    expect([](StudioSequence& s) { s.seq.groundtruth[2].head_pose->camera = "color"; }, "'head_pose' is in the color camera");
    expect([](StudioSequence& s) { s.seq.groundtruth[2].extra["torso_pose"]["camera"] = "color"; }, "'torso_pose' is not in the depth camera");
    expect([](StudioSequence& s) { s.seq.groundtruth[2].extra.erase("expression"); }, "the ground truth has no 'expression' array");
    expect([](StudioSequence& s) { s.seq.groundtruth[2].extra["expression"].erase(0); }, "'expression' has 52 weights, the rig 53");
    expect([](StudioSequence& s) { s.seq.groundtruth[2].extra["expression"][5] = 1.5; }, "'expression' holds 1.5, not a weight in [0, 1]");
    expect([](StudioSequence& s) { s.seq.groundtruth[2].extra["gaze"]["class"] = "a"; }, "'gaze.class' is not a class number");
    {
        StudioSequence s = studio_sequence();
        s.seq.groundtruth[2].extra["torso_pose"]["torso_to_camera"][0][0] = 2.0;  // not rigid
        const std::string e = error(s);
        EXPECT_NE(e.find("frames[2].torso_pose.torso_to_camera"), std::string::npos) << e;
    }
    StudioSequence none = studio_sequence();
    none.seq.groundtruth.clear();
    EXPECT_NE(error(none).find("sequence '/studio/perf' has no ground truth"), std::string::npos) << error(none);
}
