// TUM trajectory files: the real fr3/sitting_xyz ground truth parses completely, writing is exact
// and atomic, and bad lines are reported with file and line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "temp_dir.h"
#include "engine/io/tum_trajectory.h"

#ifndef HEADON_SHARED_DIR
#define HEADON_SHARED_DIR "../shared"
#endif

namespace {

namespace fs = std::filesystem;
using namespace headon::io;

const fs::path kGroundtruth = fs::path(HEADON_SHARED_DIR) / "data/rgbd/tum_fr3_sitting_xyz_meta/groundtruth.txt";

using headon::test::TempDir;

using headon::test::write_text;

using headon::test::read_text;

void expect_error_names(const headon::Error& error, const fs::path& file, const std::string& also = "") {
    EXPECT_NE(error.reason.find(file.filename().string()), std::string::npos) << error.reason;
    if (!also.empty()) {
        EXPECT_NE(error.reason.find(also), std::string::npos) << error.reason;
    }
}

TEST(TumTrajectory, RealGroundTruthParsesTo4251Poses) {
    ASSERT_TRUE(fs::exists(kGroundtruth)) << "test data missing: " << kGroundtruth;
    auto poses = read_tum_trajectory(kGroundtruth);
    ASSERT_TRUE(poses.ok()) << poses.error().reason;
    ASSERT_EQ(poses->size(), 4251u);
    // First data line: 1341845820.8614 -0.6589 -2.9733 1.3988 -0.7454 -0.0266 -0.0113 0.6660
    const TumPose& first = poses->front();
    EXPECT_DOUBLE_EQ(first.timestamp, 1341845820.8614);
    EXPECT_DOUBLE_EQ(first.translation.x, -0.6589);
    EXPECT_DOUBLE_EQ(first.translation.z, 1.3988);
    const double n = std::sqrt(0.7454 * 0.7454 + 0.0266 * 0.0266 + 0.0113 * 0.0113 + 0.6660 * 0.6660);
    EXPECT_NEAR(first.rotation.x, -0.7454 / n, 1e-12);
    EXPECT_NEAR(first.rotation.w, 0.6660 / n, 1e-12);
    for (size_t i = 1; i < poses->size(); ++i) {
        ASSERT_GT((*poses)[i].timestamp, (*poses)[i - 1].timestamp) << "line order, pose " << i;
        ASSERT_NEAR(glm::length((*poses)[i].rotation), 1.0, 1e-12);
    }
}

TEST(TumTrajectory, MatrixConversionRoundTrips) {
    const glm::dquat q = glm::normalize(glm::dquat(0.3, -0.5, 0.7, 0.2));
    const glm::dmat4 m = to_matrix(TumPose{1.0, glm::dvec3(1, -2, 3), q});
    EXPECT_EQ(m[3], glm::dvec4(1, -2, 3, 1));
    // The matrix rotates vectors like the quaternion does.
    const glm::dvec3 v(0.2, 0.4, -1.1);
    const glm::dvec3 by_matrix = glm::dvec3(m * glm::dvec4(v, 0.0));
    EXPECT_LT(glm::length(by_matrix - q * v), 1e-14);
    const TumPose back = to_tum_pose(1.0, m);
    EXPECT_NEAR(std::abs(glm::dot(back.rotation, q)), 1.0, 1e-14);
    EXPECT_GE(back.rotation.w, 0.0);
    EXPECT_EQ(back.translation, glm::dvec3(1, -2, 3));
}

TEST(TumTrajectory, WriteThenReadIsExact) {
    TempDir tmp;
    std::vector<TumPose> poses;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 50; ++i) {
        const glm::dquat q = glm::normalize(glm::dquat(u(rng), u(rng), u(rng), u(rng)));
        poses.push_back(TumPose{1341845820.8614 + i / 30.0, glm::dvec3(u(rng), u(rng), u(rng)) * 3.0, q});
    }
    const fs::path file = tmp.path() / "trajectory.txt";
    auto written = write_tum_trajectory(file, poses);
    ASSERT_TRUE(written.ok()) << written.error().reason;
    EXPECT_FALSE(fs::exists(tmp.path() / "trajectory.txt.tmp")) << "temporary left behind";
    auto back = read_tum_trajectory(file);
    ASSERT_TRUE(back.ok()) << back.error().reason;
    ASSERT_EQ(back->size(), poses.size());
    for (size_t i = 0; i < poses.size(); ++i) {
        EXPECT_EQ((*back)[i].timestamp, poses[i].timestamp);
        EXPECT_EQ((*back)[i].translation, poses[i].translation);
        // Re-normalising on read may change the last bit.
        EXPECT_NEAR(glm::length((*back)[i].rotation - poses[i].rotation), 0.0, 1e-15);
    }
}

TEST(TumTrajectory, WriteReplacesExistingFile) {
    TempDir tmp;
    const fs::path file = tmp.path() / "out.txt";
    write_text(file, "old contents that are not a trajectory\n");
    auto written = write_tum_trajectory(file, {TumPose{5.0, glm::dvec3(1, 2, 3), glm::dquat(1, 0, 0, 0)}});
    ASSERT_TRUE(written.ok()) << written.error().reason;
    const std::string text = read_text(file);
    EXPECT_EQ(text.find("old contents"), std::string::npos);
    EXPECT_NE(text.find("5 1 2 3 0 0 0 1\n"), std::string::npos) << text;
}

TEST(TumTrajectory, UnwritablePathIsNamedAndLeavesNothing) {
    TempDir tmp;
    const fs::path file = tmp.path() / "no_such_folder" / "estimate.txt";
    auto written = write_tum_trajectory(file, {TumPose{}});
    ASSERT_FALSE(written.ok());
    expect_error_names(written.error(), file);
    EXPECT_NE(written.error().reason.find("no_such_folder"), std::string::npos) << written.error().reason;
    EXPECT_TRUE(fs::is_empty(tmp.path()));

    // Target is a folder: the temporary is written, the rename fails, the temporary is removed.
    const fs::path folder = tmp.path() / "a_folder";
    fs::create_directories(folder / "child");
    auto onto_folder = write_tum_trajectory(folder, {TumPose{}});
    ASSERT_FALSE(onto_folder.ok());
    expect_error_names(onto_folder.error(), folder);
    EXPECT_FALSE(fs::exists(tmp.path() / "a_folder.tmp"));
}

TEST(TumTrajectory, CommentsAndBlankLinesAreSkipped) {
    TempDir tmp;
    const fs::path file = tmp.path() / "gt.txt";
    write_text(file, "# ground truth\n\n   # indented comment\n1.5 0 0 0 0 0 0 1\r\n\t\n2.5 1 1 1 0 0 1 0\n");
    auto poses = read_tum_trajectory(file);
    ASSERT_TRUE(poses.ok()) << poses.error().reason;
    ASSERT_EQ(poses->size(), 2u);
    EXPECT_EQ((*poses)[1].timestamp, 2.5);
    EXPECT_EQ((*poses)[1].rotation.z, 1.0);
}

TEST(TumTrajectory, ParseErrorsNameFileAndLine) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"# header\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n", "line 3"},       // 7 numbers
        {"1 0 0 0 0 0 0 1 9\n", "line 1"},                              // 9 numbers
        {"1 0 0 0 0 0 0 1\n\n2 0 0 x 0 0 0 1\n", "line 3"},             // not a number
        {"1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 inf\n", "line 2"},             // not finite
        {"1 0 0 0 0 0 0 0\n", "line 1"},                                // zero quaternion
        {"1 0 0 0 1 1 1 1\n", "line 1"},                                // norm 2
    };
    for (const auto& [text, line] : cases) {
        TempDir tmp;
        const fs::path file = tmp.path() / "broken_trajectory.txt";
        write_text(file, text);
        auto poses = read_tum_trajectory(file);
        ASSERT_FALSE(poses.ok()) << text;
        expect_error_names(poses.error(), file, line);
    }
}

TEST(TumTrajectory, MissingFileIsNamed) {
    TempDir tmp;
    auto poses = read_tum_trajectory(tmp.path() / "groundtruth.txt");
    ASSERT_FALSE(poses.ok());
    expect_error_names(poses.error(), "groundtruth.txt", "no such file");
}

TEST(TumTrajectory, PosesAreMatchedToTheFramesWithinHalfAMillisecond) {
    std::vector<TumPose> poses(2);
    poses[0].timestamp = 0.0333333;  // written with 7 decimals: 0.3 µs from frame 1's 33,333 µs
    poses[1].timestamp = 0.1000004;
    poses[1].translation = glm::dvec3(1, 2, 3);
    const auto matched = poses_at_times(poses, {0, 33'333, 66'667, 100'000, 100'600});
    ASSERT_EQ(matched.size(), 5u);
    EXPECT_FALSE(matched[0]);
    EXPECT_TRUE(matched[1]);
    EXPECT_FALSE(matched[2]);
    ASSERT_TRUE(matched[3]);
    EXPECT_EQ(matched[3]->translation, glm::dvec3(1, 2, 3));
    EXPECT_FALSE(matched[4]);  // 0.6 ms away: another frame's time
}

}  // namespace
