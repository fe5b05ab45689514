// Kinect v1: the raw-depth model, the fakenect dump tool, and — through the real libfreenect API
// against Debian's fakenect playback library — the Kinect source on real 7-Scenes Kinect frames.
//
// The playback test must run with fakenect's libfreenect.so first on the library path, so it is
// DISABLED_ here (gtest_discover_tests skips it) and run by the ctest `unit.capture_fakenect_playback`
// (tests/e2e/capture.cmake), which sets LD_LIBRARY_PATH; the test checks that fakenect really is
// the library it talks to and fails otherwise.
#include <gtest/gtest.h>

#include <dlfcn.h>
#include <libfreenect.h>

#include <cmath>
#include <cstdlib>
#include <map>

#include "engine/capture/fakenect_dump.h"
#include "engine/capture/frame_queue.h"
#include "engine/capture/kinect_depth.h"
#include "engine/io/image_io.h"
#include "engine/io/seven_scenes.h"
#include "tests/unit/temp_dir.h"

namespace headon::capture {
namespace {

using namespace std::chrono_literals;
const std::filesystem::path kSevenScenes = std::filesystem::path(HEADON_SHARED_DIR) / "data/rgbd/7scenes_redkitchen";

// |decoded − original| may be the quantisation error (the nearest raw value) plus the final
// rounding to whole millimetres.
double allowed_error_mm(uint16_t mm) { return kinect_quantisation_mm(mm) + 0.5 + 1e-9; }
// Within one quantisation step of the model's range ends the nearest raw value may lie outside.
bool near_range_end(uint16_t mm) {
    return mm - kinect_quantisation_mm(mm) < kKinectMinMm || mm + kinect_quantisation_mm(mm) > kKinectMaxMm;
}

TEST(KinectDepth, RoundTripStaysWithinTheSensorsQuantisation) {
    double worst_ratio = 0;
    for (int mm = kKinectMinMm; mm <= kKinectMaxMm; ++mm) {
        const uint16_t raw = kinect_mm_to_raw(uint16_t(mm));
        if (near_range_end(uint16_t(mm)) && raw == kKinectRawInvalid) continue;
        ASSERT_LT(raw, kKinectRawInvalid) << mm;
        const uint16_t back = kinect_raw_to_mm(raw);
        const double err = std::abs(double(back) - mm);
        ASSERT_LE(err, allowed_error_mm(uint16_t(mm))) << mm << " mm → raw " << raw << " → " << back << " mm";
        worst_ratio = std::max(worst_ratio, err / allowed_error_mm(uint16_t(mm)));
    }
    EXPECT_GT(worst_ratio, 0.5);  // the bound is tight, not vacuous
    // Half the model's step d(depth)/d(raw) = 123.6 mm · (1 + (d / 123.6 mm)²) / 2842.5:
    // 0.38 mm at 0.5 m, 22.8 mm at 4 m.
    EXPECT_NEAR(kinect_quantisation_mm(500), 0.378, 0.01);
    EXPECT_NEAR(kinect_quantisation_mm(4000), 22.8, 0.5);
}

TEST(KinectDepth, InvalidAndOutOfRangeMapToTheSensorsNoReading) {
    EXPECT_EQ(kinect_mm_to_raw(0), kKinectRawInvalid);
    EXPECT_EQ(kinect_mm_to_raw(100), kKinectRawInvalid);
    EXPECT_EQ(kinect_mm_to_raw(65535), kKinectRawInvalid);  // 7-Scenes' own invalid marker
    EXPECT_EQ(kinect_raw_to_mm(kKinectRawInvalid), 0);
    EXPECT_EQ(kinect_raw_to_mm(1500), 0);  // past the model's pole
}

TEST(FakenectDump, WritesTheRecordFormatFakenectReads) {
    test::TempDir dir("headon_fakenect_dump");
    auto stats = write_fakenect_dump(kSevenScenes, dir.path() / "dump", {.max_frames = 3});
    ASSERT_TRUE(stats) << stats.error().reason;
    EXPECT_EQ(stats->frames, 3u);
    EXPECT_GT(stats->depth_pixels, 100'000u);
    const std::string index = test::read_text(dir.path() / "dump/INDEX.txt");
    size_t lines = 0, pos = 0;
    for (std::string line; pos < index.size(); ++lines) {
        const size_t nl = index.find('\n', pos);
        line = index.substr(pos, nl - pos);
        pos = nl + 1;
        char type = 0;
        double t = 0;
        unsigned ts = 0;
        ASSERT_EQ(std::sscanf(line.c_str(), "%c-%lf-%u-", &type, &t, &ts), 3) << line;  // fakenect's own pattern
        const std::string body = test::read_text(dir.path() / "dump" / line);
        const std::string header = type == 'd' ? "P5 640 480 65535\n" : "P6 640 480 255\n";
        ASSERT_EQ(body.substr(0, header.size()), header) << line;
        EXPECT_EQ(body.size(), header.size() + 640 * 480 * (type == 'd' ? 2 : 3)) << line;
        EXPECT_NEAR(t, 1.0 + double(lines / 2) / 30.0, 1e-6) << line;
    }
    EXPECT_EQ(lines, 6u);
    auto again = write_fakenect_dump(kSevenScenes, dir.path() / "dump");
    ASSERT_FALSE(again);  // never overwrites
    EXPECT_NE(again.error().reason.find("not an empty folder"), std::string::npos);
}

TEST(FakenectPlayback, DISABLED_KinectSourceThroughLibfreenectOnRealKinectFrames) {
    Dl_info where{};
    ASSERT_NE(dladdr(reinterpret_cast<void*>(&freenect_init), &where), 0);
    ASSERT_NE(std::string(where.dli_fname).find("fakenect"), std::string::npos)
        << "libfreenect resolved to " << where.dli_fname << ", not fakenect: run through ctest (LD_LIBRARY_PATH)";

    test::TempDir dir("headon_fakenect_play");
    constexpr size_t kFrames = 10;
    auto stats = write_fakenect_dump(kSevenScenes, dir.path() / "dump", {.max_frames = kFrames});
    ASSERT_TRUE(stats) << stats.error().reason;
    ::setenv("FAKENECT_PATH", (dir.path() / "dump").c_str(), 1);

    auto source = open_source("kinect:0", {.reconnect_attempts = 1, .reconnect_interval_ms = 10});
    ASSERT_TRUE(source) << source.error().reason;
    const SourceInfo& info = (*source)->info();
    EXPECT_TRUE(info.has_color && info.has_depth);
    EXPECT_FALSE(info.depth_registered_to_color);  // fakenect 0.5.3 plays 11-bit depth only
    EXPECT_NE(info.notes.find("FREENECT_DEPTH_11BIT"), std::string::npos);

    auto sequence = io::open_seven_scenes(kSevenScenes);
    ASSERT_TRUE(sequence);
    FrameQueue q(queue_options_for(info, 16));
    ASSERT_TRUE((*source)->start(q));
    std::map<int, bool> seen;
    size_t checked_pixels = 0;
    while (auto f = q.pop(10'000ms)) {
        ASSERT_TRUE(f->color && f->depth);
        // The dump's device timestamps are the frames' times in µs: id / 30 Hz.
        const int id = int(std::lround(double(f->color->device_timestamp) * 30.0 / 1e6));
        ASSERT_EQ(f->depth->device_timestamp, f->color->device_timestamp) << "colour and depth of one frame paired";
        ASSERT_LT(size_t(id), kFrames);
        seen[id] = true;
        auto color = io::read_color(io::color_path(*sequence, sequence->frame_ids[size_t(id)]));
        auto depth = io::read_depth_png(io::depth_path(*sequence, sequence->frame_ids[size_t(id)]));
        ASSERT_TRUE(color && depth);
        EXPECT_TRUE(f->color->rgb.pixels == color->pixels) << "frame " << id << ": colour must arrive bit-exact";
        for (size_t i = 0; i < depth->pixels.size(); ++i) {
            const uint16_t mm = depth->pixels[i], got = f->depth->depth.pixels[i];
            if (mm < kKinectMinMm || mm > kKinectMaxMm || (near_range_end(mm) && got == 0)) {
                ASSERT_EQ(got, 0) << "frame " << id << " pixel " << i << ": " << mm << " mm is no reading for a Kinect";
            } else {
                ASSERT_LE(std::abs(int(got) - int(mm)), allowed_error_mm(mm)) << "frame " << id << " pixel " << i;
                ++checked_pixels;
            }
        }
    }
    EXPECT_EQ(seen.size(), kFrames) << "every recorded frame arrives";
    EXPECT_GT(checked_pixels, kFrames * 200'000);
    // The end of the recording looks like the device going away: a clear, named failure.
    EXPECT_TRUE(q.closed_with_error());
    EXPECT_NE(q.closed_reason().find("kinect:0: device disconnected"), std::string::npos) << q.closed_reason();
    EXPECT_EQ(q.stats().unpaired, 0u);
    EXPECT_EQ(q.stats().dropped, 0u);
}

}  // namespace
}  // namespace headon::capture
