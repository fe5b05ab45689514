// The torso proxy (compute/body/torso_proxy.h) on constructed depth maps: a box-shaped body under a
// "head" in front of a wall. The cut must keep the body below the neck as one component and leave
// out the wall, the head and the neck; the average must not invent depths between body and wall.
#include <gtest/gtest.h>

#include "compute/body/torso_proxy.h"
#include "compute/body/torso_tracker.h"

using namespace headon;

namespace {

const Intrinsics kCamera{.fx = 500, .fy = 500, .cx = 160, .cy = 120, .width = 320, .height = 240};
constexpr uint16_t kWall = 2300, kHead = 800, kNeck = 830, kBody = 760;

// Wall everywhere; a head (rows 40–100, columns 130–190), a neck under it (rows 100–140, columns
// 145–175) and the body (rows 125–239, columns 80–240; the neck sits behind its top edge).
Image<uint16_t> scene() {
    Image<uint16_t> d(kCamera.width, kCamera.height, kWall);
    for (int y = 0; y < d.height; ++y)
        for (int x = 0; x < d.width; ++x) {
            if (y >= 40 && y < 100 && x >= 130 && x < 190) d.at(x, y) = kHead;
            if (y >= 100 && y < 140 && x >= 145 && x < 175) d.at(x, y) = kNeck;
            if (y >= 125 && x >= 80 && x < 240) d.at(x, y) = kBody;
        }
    return d;
}

// Chin at row 100 in the head's middle column, nose bridge 40 rows above it.
body::NeckLine neck() { return {{160.0, 100.0}, 40.0}; }

}  // namespace

TEST(TorsoProxy, NeckLineFromLandmarks) {
    landmarks::LandmarkPoints points{};
    points[8] = {200, 300};
    points[27] = {203, 260};
    auto line = body::neck_line_from_landmarks(points);
    ASSERT_TRUE(line.ok());
    EXPECT_DOUBLE_EQ(line->chin_px.y, 300);
    EXPECT_DOUBLE_EQ(line->scale_px, std::hypot(3.0, 40.0));
    points[27] = points[8];
    EXPECT_FALSE(body::neck_line_from_landmarks(points).ok());
}

TEST(TorsoProxy, KeepsTheBodyBelowTheNeckAsOneComponentWithoutWallHeadOrNeck) {
    body::TorsoProxyParams params;
    params.min_pixels = 500;
    params.shoulder_gap = 0.4;  // with the shoulders beside the neck
    auto average = body::average_depth({scene()}, params);
    ASSERT_TRUE(average.ok());
    auto region = body::torso_region(*average, {neck()}, params);
    ASSERT_TRUE(region.ok()) << region.error().reason;
    EXPECT_NEAR(region->chin_depth_m, kHead * 1e-3, 1e-6);
    // Under the neck (row 140 and below, neck_gap 1 × 40 px) the whole body is in; beside the neck
    // (more than 0.8 × 40 px from column 160) it starts at row 116 (shoulder_gap 0.4), i.e. at the
    // body's top edge (row 125).
    const int below = (240 - 140) * 160, shoulders = (140 - 125) * ((128 - 80) + (240 - 192));
    EXPECT_EQ(region->pixels, below + shoulders);
    const Image<uint16_t> depth = scene();
    for (int y = 0; y < 240; ++y)
        for (int x = 0; x < 320; ++x) {
            const bool in = region->mask.at(x, y) != 0;
            if (depth.at(x, y) == kWall) {
                EXPECT_FALSE(in) << "wall at " << x << "," << y;
            }
            if (y < 125) {
                EXPECT_FALSE(in) << "above the body at " << x << "," << y;
            }
        }
    EXPECT_FALSE(region->mask.at(160, 130));  // the neck column above the cut
    EXPECT_TRUE(region->mask.at(100, 130));   // the shoulder beside it
    EXPECT_TRUE(region->mask.at(160, 200));   // the chest
}

TEST(TorsoProxy, ADepthStepSplitsTheForeground) {
    // A box in front of the chest's left part (12 cm closer): the largest component is the rest.
    Image<uint16_t> d = scene();
    for (int y = 150; y < 240; ++y)
        for (int x = 80; x < 120; ++x) d.at(x, y) = kBody - 120;
    body::TorsoProxyParams params;
    params.min_pixels = 500;
    auto region = body::torso_region(*body::average_depth({d}, params), {neck()}, params);
    ASSERT_TRUE(region.ok()) << region.error().reason;
    EXPECT_FALSE(region->mask.at(100, 200));
    EXPECT_TRUE(region->mask.at(200, 200));
}

TEST(TorsoProxy, NoBodyBelowTheNeckIsAnError) {
    Image<uint16_t> d(kCamera.width, kCamera.height, kWall);
    for (int y = 40; y < 100; ++y)
        for (int x = 130; x < 190; ++x) d.at(x, y) = kHead;
    body::TorsoProxyParams params;
    auto region = body::torso_region(*body::average_depth({d}, params), {neck()}, params);
    ASSERT_FALSE(region.ok());
    EXPECT_NE(region.error().reason.find("no body below the neck"), std::string::npos) << region.error().reason;
    // And no depth on the face at all.
    auto empty = body::torso_region(Image<float>(320, 240, 0.f), {neck()}, params);
    ASSERT_FALSE(empty.ok());
    EXPECT_NE(empty.error().reason.find("no depth on the face"), std::string::npos);
}

TEST(TorsoProxy, AverageKeepsConsistentSamplesOnly) {
    body::TorsoProxyParams params;  // consistency 2 cm, half the frames
    std::vector<Image<uint16_t>> frames;
    const uint16_t values[4] = {800, 802, 2300, 804};  // one frame sees the wall (a silhouette flicker)
    for (uint16_t v : values) frames.emplace_back(2, 1, v);
    frames[0].at(1, 0) = 0, frames[1].at(1, 0) = 0, frames[2].at(1, 0) = 0;  // pixel 1: valid in one frame of 4
    auto average = body::average_depth(frames, params);
    ASSERT_TRUE(average.ok());
    EXPECT_NEAR(average->at(0, 0), 0.802f, 1e-6f);  // the wall sample is not averaged in
    EXPECT_EQ(average->at(1, 0), 0.f);               // too few valid samples: invalid
    frames.emplace_back(3, 1);
    EXPECT_FALSE(body::average_depth(frames, params).ok());  // sizes differ
}

TEST(TorsoProxy, MeshOfTheRegionFacesTheCamera) {
    body::TorsoProxyParams params;
    params.min_pixels = 500;
    auto proxy = body::build_torso_proxy({scene(), scene()}, {neck(), neck()}, kCamera, params);
    ASSERT_TRUE(proxy.ok()) << proxy.error().reason;
    ASSERT_FALSE(proxy->mesh.triangles.empty());
    ASSERT_EQ(proxy->mesh.normals.size(), proxy->mesh.positions.size());
    for (size_t i = 0; i < proxy->mesh.positions.size(); ++i) {
        EXPECT_NEAR(proxy->mesh.positions[i].z, kBody * 1e-3f, 1e-5f);
        EXPECT_LT(proxy->mesh.normals[i].z, -0.99f);
    }
    // Every vertex back-projects into the region.
    for (const glm::vec3& p : proxy->mesh.positions) {
        const int x = int(p.x / p.z * kCamera.fx + kCamera.cx), y = int(p.y / p.z * kCamera.fy + kCamera.cy);
        EXPECT_TRUE(proxy->region.mask.at(x, y)) << x << "," << y;
    }
}

TEST(TorsoProxy, FramesAreClearedAboveTheNeck) {
    body::TorsoProxyParams params;
    params.shoulder_gap = 0.4;
    const Image<uint16_t> cleared = body::clear_above_neck(scene(), neck(), params);
    EXPECT_EQ(cleared.at(160, 130), 0);      // the neck
    EXPECT_EQ(cleared.at(160, 60), 0);       // the head
    EXPECT_EQ(cleared.at(100, 130), kBody);  // the shoulder
    EXPECT_EQ(cleared.at(160, 200), kBody);  // the chest
}
