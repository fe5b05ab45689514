// Depth background subtraction (compute/depth/depth_background.h): which samples go, the margin's
// rounding, pixels without background depth, and bad input.
#include <gtest/gtest.h>

#include "compute/depth/depth_background.h"
#include "tests/unit/temp_dir.h"

using namespace headon;

TEST(DepthBackground, RemovesSamplesAtOrBehindTheBackgroundLessTheMargin) {
    Image<uint16_t> background(6, 1), frame(6, 1);
    background.pixels = {2000, 2000, 2000, 2000, 0, 2000};
    frame.pixels = {1899, 1900, 1950, 2100, 1500, 0};
    auto removed = depth::remove_depth_background(frame, background, 0.1);
    ASSERT_TRUE(removed) << removed.error().reason;
    // 1899 is in front of 2000 − 100: kept; 1900 is exactly at it: background; behind: background;
    // no background depth: kept; an invalid sample stays invalid and is not counted.
    EXPECT_EQ(frame.pixels, (std::vector<uint16_t>{1899, 0, 0, 0, 1500, 0}));
    EXPECT_EQ(*removed, 3u);
}

TEST(DepthBackground, MarginRoundsToWholeMillimetres) {
    Image<uint16_t> background(2, 1), frame(2, 1);
    background.pixels = {1000, 1000};
    frame.pixels = {950, 949};
    ASSERT_TRUE(depth::remove_depth_background(frame, background, 0.0504));  // 50 mm
    EXPECT_EQ(frame.pixels, (std::vector<uint16_t>{0, 949}));
}

TEST(DepthBackground, BadInputIsAnError) {
    Image<uint16_t> background(2, 1), frame(3, 1);
    auto sizes = depth::remove_depth_background(frame, background, 0.1);
    ASSERT_FALSE(sizes);
    EXPECT_NE(sizes.error().reason.find("3×1"), std::string::npos) << sizes.error().reason;
    Image<uint16_t> same(2, 1);
    EXPECT_FALSE(depth::remove_depth_background(same, background, -0.01));
    EXPECT_FALSE(depth::remove_depth_background(same, background, std::nan("")));
}

TEST(DepthBackground, MissingBackgroundFolderNamesIt) {
    test::TempDir dir;
    Intrinsics camera;
    camera.width = 640;
    camera.height = 480;
    auto loaded = depth::load_depth_background(dir.path() / "no_such_background", camera);
    ASSERT_FALSE(loaded);
    EXPECT_NE(loaded.error().reason.find("no_such_background"), std::string::npos) << loaded.error().reason;
}
