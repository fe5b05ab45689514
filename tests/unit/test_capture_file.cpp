// The file source (a sequence folder, 7-Scenes, a video) and recording: record → play is
// bit-exact for depth (and colour, and timestamps); real-time pacing follows the timestamps; the
// upload pass packs frames the way compute/depth reads them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "compute/depth/depth_upload.h"
#include "engine/capture/file_source.h"
#include "engine/capture/frame_upload.h"
#include "engine/util/pixel_packing.h"
#include "engine/capture/recorder.h"
#include "engine/io/image_io.h"
#include "engine/io/sequence.h"
#include "engine/io/seven_scenes.h"
#include "tests/unit/temp_dir.h"

namespace headon::capture {
namespace {

using namespace std::chrono_literals;
const std::filesystem::path kSevenScenes = std::filesystem::path(HEADON_SHARED_DIR) / "data/rgbd/7scenes_redkitchen";

TEST(CaptureFile, RecordThenPlayIsBitExactForDepthColourAndTimestamps) {
    test::TempDir dir("headon_capture_roundtrip");
    auto source = open_source("file:" + kSevenScenes.string() + "?pace=fast&frames=12");
    ASSERT_TRUE(source) << source.error().reason;
    EXPECT_TRUE((*source)->info().has_color && (*source)->info().has_depth);
    auto recorded = record_sequence(**source, dir.path() / "rec", {});
    ASSERT_TRUE(recorded) << recorded.error().reason;
    EXPECT_EQ(recorded->frames, 12u);
    EXPECT_FALSE(recorded->device_lost);
    EXPECT_EQ(recorded->queue.dropped, 0u);  // a waiting file source is throttled, never dropped
    EXPECT_EQ(recorded->queue.unpaired, 0u);

    // Play the recording back through a second file source and compare with the original files.
    auto replay = open_source("file:" + (dir.path() / "rec").string() + "?pace=fast");
    ASSERT_TRUE(replay) << replay.error().reason;
    auto original = io::open_seven_scenes(kSevenScenes);
    ASSERT_TRUE(original);
    FrameQueue q(queue_options_for((*replay)->info(), 2));
    ASSERT_TRUE((*replay)->start(q));
    size_t n = 0;
    while (auto f = q.pop(5000ms)) {
        ASSERT_LT(n, 12u);
        const int id = original->frame_ids[n];
        auto depth = io::read_depth_png(io::depth_path(*original, id));
        ASSERT_TRUE(depth);
        ASSERT_TRUE(f->depth && f->color);
        EXPECT_EQ(f->depth->depth.pixels, depth->pixels) << "frame " << n;
        auto color = io::read_color(io::color_path(*original, id));
        ASSERT_TRUE(color) << color.error().reason;
        EXPECT_TRUE(f->color->rgb.pixels == color->pixels) << "frame " << n;
        EXPECT_EQ(f->timestamp_us(), int64_t(std::llround(id * 1e6 / 30.0))) << "frame " << n;
        ++n;
    }
    EXPECT_EQ(n, 12u);
    EXPECT_FALSE(q.closed_with_error()) << q.closed_reason();
    EXPECT_EQ((*replay)->status().state, SourceState::ended);
    EXPECT_EQ((*replay)->info().depth_unit_m, 0.001);
}

TEST(CaptureFile, RealtimePacingFollowsTimestamps) {
    auto source = open_source("file:" + kSevenScenes.string() + "?frames=6");  // 30 Hz: 5 intervals = 167 ms
    ASSERT_TRUE(source) << source.error().reason;
    EXPECT_NEAR((*source)->info().nominal_fps, 30.0, 0.01);
    FrameQueue q(queue_options_for((*source)->info(), 8));
    const auto start = std::chrono::steady_clock::now();
    ASSERT_TRUE((*source)->start(q));
    std::vector<int64_t> arrivals;
    while (auto f = q.pop(5000ms)) arrivals.push_back(f->arrival_us());
    const auto elapsed = std::chrono::steady_clock::now() - start;
    ASSERT_EQ(arrivals.size(), 6u);
    EXPECT_GE(elapsed, 160ms);
    // Arrival is when the frame came due: 33 333 µs apart, to scheduling accuracy.
    for (size_t i = 1; i < arrivals.size(); ++i) EXPECT_NEAR(double(arrivals[i] - arrivals[0]), double(i) * 33'333.0, 1'000.0) << i;
}

TEST(CaptureFile, LoopingKeepsTimestampsIncreasing) {
    auto source = open_source("file:" + kSevenScenes.string() + "?pace=fast&frames=3&loop=1");
    ASSERT_TRUE(source) << source.error().reason;
    FrameQueue q(queue_options_for((*source)->info(), 2));
    ASSERT_TRUE((*source)->start(q));
    int64_t last = -1;
    for (int i = 0; i < 8; ++i) {
        auto f = q.pop(5000ms);
        ASSERT_TRUE(f);
        EXPECT_GT(f->timestamp_us(), last);
        last = f->timestamp_us();
    }
    (*source)->stop();
    EXPECT_EQ(last, int64_t(std::llround(7 * 1e6 / 30.0)));
}

TEST(CaptureFile, VideoFilesPlayAsColourOnly) {
    auto source = open_source("file:" + std::string(HEADON_SHARED_DIR) + "/data/video/short_hamilton_clip.mp4?pace=fast&frames=4");
    ASSERT_TRUE(source) << source.error().reason;
    EXPECT_TRUE((*source)->info().has_color);
    EXPECT_FALSE((*source)->info().has_depth);
    FrameQueue q(queue_options_for((*source)->info()));
    ASSERT_TRUE((*source)->start(q));
    int n = 0;
    while (auto f = q.pop(5000ms)) {
        EXPECT_EQ(f->color->rgb.width, 640);
        ++n;
    }
    EXPECT_EQ(n, 4);
}

TEST(CaptureFile, BadInputNamesTheFile) {
    test::TempDir dir("headon_capture_bad");
    auto missing = open_source("file:" + (dir.path() / "nothing").string());
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().reason.find("nothing"), std::string::npos) << missing.error().reason;
    // A sequence.json that is not JSON: the reader's message, naming the file.
    std::filesystem::create_directories(dir.path() / "broken");
    test::write_text(dir.path() / "broken/sequence.json", "{\"version\": 1, ");
    auto broken = open_source("file:" + (dir.path() / "broken").string());
    ASSERT_FALSE(broken);
    EXPECT_NE(broken.error().reason.find("sequence.json"), std::string::npos) << broken.error().reason;
}

TEST(CaptureFile, RecordingRefusesToReplaceAForeignFolder) {
    test::TempDir dir("headon_capture_foreign");
    std::filesystem::create_directories(dir.path() / "home/keep");
    auto source = open_source("file:" + kSevenScenes.string() + "?pace=fast&frames=2");
    ASSERT_TRUE(source);
    auto recorded = record_sequence(**source, dir.path() / "home", {.overwrite = true});
    ASSERT_FALSE(recorded);
    EXPECT_NE(recorded.error().reason.find("not a sequence folder"), std::string::npos) << recorded.error().reason;
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "home/keep"));
}

TEST(CaptureUpload, PacksLikeTheDepthStageAndAddsLiveUploadPasses) {
    Image<uint16_t> depth(5, 3);
    Image<glm::u8vec3> rgb(5, 3);
    for (size_t i = 0; i < depth.pixels.size(); ++i) {
        depth.pixels[i] = uint16_t(i * 1000 + 7);
        rgb.pixels[i] = glm::u8vec3(uint8_t(i), uint8_t(2 * i), uint8_t(255 - i));
    }
    std::vector<uint32_t> d, c;
    pack_depth_words(depth, d);  // what add_upload packs
    pack_rgba_words(rgb, c);
    EXPECT_EQ(d, depth::pack_depth(depth));  // odd pixel count: the padding word matches too
    EXPECT_EQ(c, depth::pack_rgba(rgb));

    SourceInfo info{.spec = "test", .has_color = true, .has_depth = true, .color_width = 5, .color_height = 3,
                    .depth_width = 5, .depth_height = 3};
    auto uploader = FrameUploader::create(nullptr, info);
    ASSERT_TRUE(uploader);
    CapturedFrame frame;
    frame.color = ColorFrame{.rgb = rgb};
    frame.depth = DepthFrame{.depth = depth};
    graph::FrameGraph graph(nullptr, nullptr);
    auto up = uploader->add_upload(graph, frame);
    ASSERT_TRUE(up) << up.error().reason;
    ASSERT_TRUE(graph.compile());
    auto live = graph.live_pass_names();
    EXPECT_NE(std::find(live.begin(), live.end(), "capture.upload.depth"), live.end());
    EXPECT_NE(std::find(live.begin(), live.end(), "capture.upload.color"), live.end());

    frame.depth->depth = Image<uint16_t>(4, 3);
    graph::FrameGraph other(nullptr, nullptr);
    auto wrong = uploader->add_upload(other, frame);
    ASSERT_FALSE(wrong);
    EXPECT_NE(wrong.error().reason.find("depth frame is 4x3, the stream is 5x3"), std::string::npos);
}

}  // namespace
}  // namespace headon::capture
