// The latest-frame queue: pairing colour with depth by timestamp, dropping the oldest complete
// frame when the consumer is slow (counted), dropping frames that find no partner (counted), and
// closing.
#include <gtest/gtest.h>

#include <thread>

#include "engine/capture/frame_queue.h"

namespace headon::capture {
namespace {

using namespace std::chrono_literals;

ColorFrame color_at(int64_t t, uint64_t seq = 0) { return ColorFrame{.timestamp_us = t, .arrival_us = t, .sequence = seq, .rgb = Image<glm::u8vec3>(2, 2)}; }
DepthFrame depth_at(int64_t t, uint64_t seq = 0) { return DepthFrame{.timestamp_us = t, .arrival_us = t, .sequence = seq, .depth = Image<uint16_t>(2, 2)}; }

TEST(CaptureQueue, PairsByNearestTimestampInEitherOrder) {
    FrameQueue q({.capacity = 4, .max_pair_gap_us = 10'000});
    q.push_color(color_at(0));
    q.push_depth(depth_at(3'000));       // pairs with colour 0
    q.push_depth(depth_at(33'000));      // depth first this time
    q.push_color(color_at(36'000));      // pairs with depth 33000
    auto a = q.pop(0ms), b = q.pop(0ms);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->color->timestamp_us, 0);
    EXPECT_EQ(a->depth->timestamp_us, 3'000);
    EXPECT_EQ(b->color->timestamp_us, 36'000);
    EXPECT_EQ(b->depth->timestamp_us, 33'000);
    EXPECT_FALSE(q.pop(0ms));
    const auto s = q.stats();
    EXPECT_EQ(s.completed, 2u);
    EXPECT_EQ(s.unpaired, 0u);
    EXPECT_EQ(s.max_pair_gap_seen_us, 3'000u);
}

TEST(CaptureQueue, FramesWithoutPartnerAreDroppedAndCounted) {
    FrameQueue q({.capacity = 4, .max_pair_gap_us = 5'000});
    q.push_color(color_at(0));        // its depth was lost
    q.push_color(color_at(33'000));
    q.push_depth(depth_at(34'000));   // pairs with 33000; colour 0 can never pair now
    auto f = q.pop(0ms);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->color->timestamp_us, 33'000);
    EXPECT_EQ(q.stats().unpaired, 1u);
    // A depth frame far from every colour frame waits, then is pruned when colour moves past it.
    q.push_depth(depth_at(50'000));
    q.push_color(color_at(66'000));   // 16 ms away: no pair; depth 50000 is now hopeless
    EXPECT_FALSE(q.pop(0ms));
    EXPECT_EQ(q.stats().unpaired, 2u);
}

TEST(CaptureQueue, SlowConsumerLosesTheOldestAndDropsAreCounted) {
    FrameQueue q({.expect_depth = false, .capacity = 2});
    for (int i = 0; i < 5; ++i) q.push_color(color_at(i * 33'000, uint64_t(i)));
    auto a = q.pop(0ms), b = q.pop(0ms);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->color->sequence, 3u);  // the newest two survive
    EXPECT_EQ(b->color->sequence, 4u);
    EXPECT_EQ(q.stats().dropped, 3u);
    EXPECT_EQ(q.stats().delivered, 2u);
}

TEST(CaptureQueue, WaitingProducerIsThrottledNotDropped) {
    FrameQueue q({.expect_depth = false, .capacity = 1});
    std::thread producer([&] {
        for (int i = 0; i < 20; ++i) q.push_color(color_at(i, uint64_t(i)), /*wait_if_full=*/true);
        q.close("end", false);
    });
    uint64_t expected = 0;
    while (auto f = q.pop(2000ms)) EXPECT_EQ(f->color->sequence, expected++);
    producer.join();
    EXPECT_EQ(expected, 20u);
    EXPECT_EQ(q.stats().dropped, 0u);
    EXPECT_TRUE(q.closed());
    EXPECT_FALSE(q.closed_with_error());
}

TEST(CaptureQueue, CloseWakesTheConsumerAndKeepsTheFirstReason) {
    FrameQueue q({.expect_depth = false});
    std::thread closer([&] {
        std::this_thread::sleep_for(20ms);
        q.close("v4l2:/dev/video0: device disconnected", true);
        q.close("stopped", false);
    });
    const auto start = std::chrono::steady_clock::now();
    EXPECT_FALSE(q.pop(5000ms));
    closer.join();
    EXPECT_LT(std::chrono::steady_clock::now() - start, 2000ms);
    EXPECT_TRUE(q.closed_with_error());
    EXPECT_EQ(q.closed_reason(), "v4l2:/dev/video0: device disconnected");
    EXPECT_FALSE(q.push_color(color_at(1)));
}

TEST(CaptureQueue, ClosingCountsFramesStillWaitingForAPartner) {
    FrameQueue q({.capacity = 2, .max_pair_gap_us = 1'000});
    q.push_color(color_at(0));
    q.close("end", false);
    EXPECT_EQ(q.stats().unpaired, 1u);
}

TEST(CaptureSpec, ParsesKindsLocationsAndOptions) {
    auto s = parse_source_spec("v4l2:/dev/video2?format=mjpeg&width=1280&height=720");
    ASSERT_TRUE(s) << s.error().reason;
    EXPECT_EQ(s->kind, "v4l2");
    EXPECT_EQ(s->location, "/dev/video2");
    EXPECT_EQ(s->options.at("format"), "mjpeg");
    EXPECT_EQ(s->options.at("height"), "720");
    EXPECT_TRUE(parse_source_spec("kinect:0"));
    EXPECT_TRUE(parse_source_spec("file:/tmp/x"));
}

TEST(CaptureSpec, RefusesMalformedNames) {
    for (const char* bad : {"/dev/video0", "webcam:0", "v4l2:", "v4l2:/dev/video0?width", "v4l2:/dev/video0?=3", "file:x?a=1&&b=2"}) {
        auto s = parse_source_spec(bad);
        EXPECT_FALSE(s) << bad;
        if (!s) {
            EXPECT_NE(s.error().reason.find(bad), std::string::npos) << s.error().reason;
        }
    }
    EXPECT_NE(parse_source_spec("webcam:0").error().reason.find("unknown kind 'webcam'"), std::string::npos);
}

TEST(CaptureSpec, AbsurdParametersAreRefused) {
    auto fps = open_source("v4l2:/dev/video0?fps=10000");
    ASSERT_FALSE(fps);
    EXPECT_NE(fps.error().reason.find("fps=10000"), std::string::npos) << fps.error().reason;
    auto width = open_source("v4l2:/dev/video0?width=0");
    ASSERT_FALSE(width);
    EXPECT_NE(width.error().reason.find("width=0"), std::string::npos) << width.error().reason;
    auto option = open_source("kinect:0?exposure=3");
    ASSERT_FALSE(option);
    EXPECT_NE(option.error().reason.find("unknown option 'exposure'"), std::string::npos) << option.error().reason;
    auto index = open_source("kinect:-1");
    ASSERT_FALSE(index);
    EXPECT_NE(index.error().reason.find("kinect:-1"), std::string::npos);
    auto pace = open_source("file:/tmp?pace=warp");
    ASSERT_FALSE(pace);
    EXPECT_NE(pace.error().reason.find("pace=warp"), std::string::npos);
}

}  // namespace
}  // namespace headon::capture
