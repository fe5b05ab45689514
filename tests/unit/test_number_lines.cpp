// The one tokeniser of small number files (engine/io/number_lines.h), as the 7-Scenes reader and the
// importers use it: comments and blank lines, line numbers in errors, and a 7-Scenes pose with a
// comment line (which the reader's own copy used to refuse).
#include <gtest/gtest.h>

#include "engine/io/number_lines.h"
#include "engine/io/seven_scenes.h"
#include "tests/unit/temp_dir.h"

using namespace headon;

TEST(NumberLines, SkipsCommentsAndBlankLinesAndKeepsLineNumbers) {
    test::TempDir dir;
    test::write_text(dir.path() / "a.txt", "# header\n\n1 2.5\n  # indented comment\n-3e-2\t4\n");
    auto lines = io::read_number_lines(dir.path() / "a.txt", "test file");
    ASSERT_TRUE(lines) << lines.error().reason;
    ASSERT_EQ(lines->size(), 2u);
    EXPECT_EQ((*lines)[0].line, 3);
    EXPECT_EQ((*lines)[0].numbers, (std::vector<double>{1, 2.5}));
    EXPECT_EQ((*lines)[1].line, 5);
    EXPECT_EQ((*lines)[1].numbers, (std::vector<double>{-0.03, 4}));
    auto flat = io::read_numbers(dir.path() / "a.txt", "test file");
    ASSERT_TRUE(flat);
    EXPECT_EQ(*flat, (std::vector<double>{1, 2.5, -0.03, 4}));
}

TEST(NumberLines, BadTokensAndMissingFilesNameFileAndLine) {
    test::TempDir dir;
    test::write_text(dir.path() / "b.txt", "1 2\n3 x4\n");
    auto bad = io::read_number_lines(dir.path() / "b.txt", "pose file");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().reason.find("pose file '"), std::string::npos) << bad.error().reason;
    EXPECT_NE(bad.error().reason.find("line 2: 'x4' is not a finite number"), std::string::npos) << bad.error().reason;
    test::write_text(dir.path() / "c.txt", "1 inf\n");
    EXPECT_FALSE(io::read_numbers(dir.path() / "c.txt", "x"));
    auto missing = io::read_numbers(dir.path() / "none.txt", "camera intrinsics");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().reason.find("none.txt': no such file"), std::string::npos) << missing.error().reason;
}

TEST(NumberLines, SevenScenesPoseMayCarryAComment) {
    test::TempDir dir;
    test::write_text(dir.path() / "frame-000000.pose.txt",
                     "# camera to world\n1 0 0 0.5\n0 1 0 0\n0 0 1 -0.25\n0 0 0 1\n");
    auto pose = io::read_pose_matrix(dir.path() / "frame-000000.pose.txt");
    ASSERT_TRUE(pose) << pose.error().reason;
    EXPECT_EQ((*pose)[3][0], 0.5);
    EXPECT_EQ((*pose)[3][2], -0.25);
}
