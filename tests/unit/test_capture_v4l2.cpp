// The V4L2 source against the in-process device double (v4l2_device_double.h), which follows the
// V4L2 specification: negotiation, mmap streaming, EAGAIN, unplug (ENODEV) and reconnection, each
// pixel format decoded and checked against known pixels, and refusals.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/mman.h>

#include <cerrno>
#include <cmath>
#include <thread>

#include <turbojpeg.h>

#include "engine/capture/frame_queue.h"
#include "engine/capture/pixel_decode.h"
#include "engine/capture/recorder.h"
#include "engine/capture/v4l2_device_double.h"
#include "engine/capture/v4l2_source.h"
#include "engine/io/sequence.h"
#include "tests/unit/temp_dir.h"

namespace headon::capture {
namespace {

using namespace std::chrono_literals;
constexpr const char* kPath = "/dev/video0";

V4l2DoubleDevice webcam() {
    V4l2DoubleDevice d;
    d.path = kPath;
    d.formats = {
        {V4L2_PIX_FMT_MJPEG, "Motion-JPEG", {{1280, 720}, {640, 480}, {320, 240}}, {30, 15}},
        {V4L2_PIX_FMT_YUYV, "YUYV 4:2:2", {{640, 480}, {320, 240}}, {30, 15, 5}},
        {V4L2_PIX_FMT_NV12, "Y/CbCr 4:2:0", {{640, 480}}, {30}},
    };
    return d;
}

V4l2DoubleDevice depth_camera() {
    V4l2DoubleDevice d;
    d.path = "/dev/video2";
    d.card = "Intel(R) RealSense(TM) Depth Camera (double)";
    d.formats = {{V4L2_PIX_FMT_Z16, "16-bit Depth", {{848, 480}, {640, 480}}, {90, 30}}};
    return d;
}

std::unique_ptr<CaptureSource> open(V4l2DeviceDouble& dbl, const std::string& spec, int attempts = 3) {
    auto parsed = parse_source_spec(spec);
    EXPECT_TRUE(parsed) << parsed.error().reason;
    auto source = open_v4l2_source(*parsed, dbl, {.reconnect_attempts = attempts, .reconnect_interval_ms = 20});
    EXPECT_TRUE(source) << source.error().reason;
    return source ? std::move(*source) : nullptr;
}

// BT.601 limited range, the conversion V4L2's default YUV encoding for these formats implies.
glm::ivec3 yuv_to_rgb(int y, int u, int v) {
    const double c = 1.164 * (y - 16), d = u - 128, e = v - 128;
    auto clamp = [](double x) { return int(std::lround(std::min(255.0, std::max(0.0, x)))); };
    return {clamp(c + 1.596 * e), clamp(c - 0.392 * d - 0.813 * e), clamp(c + 2.017 * d)};
}

void expect_near(glm::u8vec3 got, glm::ivec3 want, int tolerance, int x, int y) {
    for (int k = 0; k < 3; ++k)
        ASSERT_LE(std::abs(int(got[k]) - want[k]), tolerance) << "pixel " << x << "," << y << " channel " << k << ": got "
                                                              << int(got[k]) << ", want " << want[k];
}

// Y varies along x, U along y, V across blocks: every pixel is known.
int test_y(int x, int y) { return 16 + (x * 7 + y * 3) % 220; }
int test_u(int x, int y) { return 16 + ((x / 2) * 5 + y * 11) % 225; }
int test_v(int x, int y) { return 16 + ((x / 2) * 13 + y * 2) % 225; }

std::vector<uint8_t> make_yuyv(int w, int h) {
    std::vector<uint8_t> b(size_t(w) * size_t(h) * 2);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; x += 2) {
            uint8_t* p = &b[(size_t(y) * size_t(w) + size_t(x)) * 2];
            p[0] = uint8_t(test_y(x, y)), p[1] = uint8_t(test_u(x, y)), p[2] = uint8_t(test_y(x + 1, y)), p[3] = uint8_t(test_v(x, y));
        }
    return b;
}

std::vector<uint8_t> make_nv12(int w, int h) {
    std::vector<uint8_t> b(size_t(w) * size_t(h) * 3 / 2);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) b[size_t(y) * size_t(w) + size_t(x)] = uint8_t(test_y(x, y));
    for (int y = 0; y < h / 2; ++y)
        for (int x = 0; x < w; x += 2) {
            uint8_t* p = &b[size_t(w) * size_t(h) + size_t(y) * size_t(w) + size_t(x)];
            p[0] = uint8_t(test_u(x, 2 * y)), p[1] = uint8_t(test_v(x, 2 * y));
        }
    return b;
}

// 16×16 blocks of flat colour (JPEG reproduces flat blocks almost exactly at quality 100, 4:4:4).
glm::u8vec3 block_color(int x, int y) {
    const int bx = x / 16, by = y / 16;
    return {uint8_t((bx * 37) % 256), uint8_t((by * 53) % 256), uint8_t(((bx + by) * 29) % 256)};
}

std::vector<uint8_t> make_jpeg(int w, int h) {
    std::vector<uint8_t> rgb(size_t(w) * size_t(h) * 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::u8vec3 c = block_color(x, y);
            std::memcpy(&rgb[(size_t(y) * size_t(w) + size_t(x)) * 3], &c, 3);
        }
    tjhandle tj = tjInitCompress();
    unsigned char* out = nullptr;
    unsigned long size = 0;
    EXPECT_EQ(tjCompress2(tj, rgb.data(), w, w * 3, h, TJPF_RGB, &out, &size, TJSAMP_444, 100, 0), 0);
    std::vector<uint8_t> jpeg(out, out + size);
    tjFree(out);
    tjDestroy(tj);
    return jpeg;
}

std::optional<CapturedFrame> deliver_and_pop(V4l2DeviceDouble& dbl, FrameQueue& q, const std::string& path,
                                             const std::vector<uint8_t>& bytes, int64_t ts) {
    EXPECT_TRUE(dbl.wait_for_queued_buffer(path, 2000));
    EXPECT_TRUE(dbl.deliver(path, bytes, ts));
    return q.pop(2000ms);
}

TEST(CaptureV4l2, NegotiatesTheRequestedFormatSizeAndRate) {
    V4l2DeviceDouble dbl({webcam()});
    auto source = open(dbl, "v4l2:/dev/video0?format=yuyv&width=330&height=250&fps=14");
    ASSERT_TRUE(source);
    const auto o = dbl.observe(kPath);
    EXPECT_EQ(o.pixelformat, uint32_t(V4L2_PIX_FMT_YUYV));
    EXPECT_EQ(o.width, 320u);  // nearest listed size
    EXPECT_EQ(o.height, 240u);
    EXPECT_EQ(o.fps_denominator, 15u);  // nearest listed rate
    EXPECT_EQ(o.buffers, 4u);
    EXPECT_EQ(o.mapped, 4u);
    EXPECT_EQ(o.queued, 4u);
    EXPECT_TRUE(o.streaming);
    EXPECT_EQ(source->info().color_width, 320);
    EXPECT_DOUBLE_EQ(source->info().nominal_fps, 15.0);
    EXPECT_NE(source->info().notes.find("YUYV 320x240"), std::string::npos) << source->info().notes;
    source.reset();
    const auto closed = dbl.observe(kPath);
    EXPECT_EQ(closed.open_handles, 0);  // everything unmapped and closed
    EXPECT_EQ(closed.mapped, 0u);
    EXPECT_FALSE(closed.streaming);
}

TEST(CaptureV4l2, DefaultsPreferUncompressedFormats) {
    V4l2DeviceDouble dbl({webcam()});
    auto source = open(dbl, "v4l2:/dev/video0");
    ASSERT_TRUE(source);
    EXPECT_EQ(dbl.observe(kPath).pixelformat, uint32_t(V4L2_PIX_FMT_YUYV));
    EXPECT_EQ(dbl.observe(kPath).width, 640u);
}

TEST(CaptureV4l2, StreamsYuyvWithDriverTimestampsAndKnownPixels) {
    V4l2DeviceDouble dbl({webcam()});
    auto source = open(dbl, "v4l2:/dev/video0?format=yuyv");
    ASSERT_TRUE(source);
    FrameQueue q(queue_options_for(source->info(), 8));
    ASSERT_TRUE(source->start(q));
    const auto bytes = make_yuyv(640, 480);
    for (int i = 0; i < 3; ++i) {
        auto f = deliver_and_pop(dbl, q, kPath, bytes, 1'000'000 + i * 33'333);
        ASSERT_TRUE(f && f->color);
        EXPECT_EQ(f->color->timestamp_us, 1'000'000 + i * 33'333);  // the driver's, not the arrival time
        EXPECT_EQ(f->color->sequence, uint64_t(i));
        if (i == 0)
            for (int y = 0; y < 480; y += 7)
                for (int x = 0; x < 640; x += 5)
                    expect_near(f->color->rgb.at(x, y), yuv_to_rgb(test_y(x, y), test_u(x, y), test_v(x, y)), 2, x, y);
    }
    EXPECT_EQ(source->status().color_frames, 3u);
    source->stop();
}

TEST(CaptureV4l2, DecodesNv12) {
    V4l2DeviceDouble dbl({webcam()});
    auto source = open(dbl, "v4l2:/dev/video0?format=nv12");
    ASSERT_TRUE(source);
    FrameQueue q(queue_options_for(source->info()));
    ASSERT_TRUE(source->start(q));
    auto f = deliver_and_pop(dbl, q, kPath, make_nv12(640, 480), 5);
    ASSERT_TRUE(f && f->color);
    for (int y = 0; y < 480; y += 3)
        for (int x = 0; x < 640; x += 3)
            expect_near(f->color->rgb.at(x, y), yuv_to_rgb(test_y(x, y), test_u(x & ~1, y & ~1), test_v(x & ~1, y & ~1)), 2, x, y);
}

TEST(CaptureV4l2, DecodesMjpegWithLibjpegTurbo) {
    V4l2DeviceDouble dbl({webcam()});
    auto source = open(dbl, "v4l2:/dev/video0?format=mjpeg&width=640&height=480");
    ASSERT_TRUE(source);
    FrameQueue q(queue_options_for(source->info()));
    ASSERT_TRUE(source->start(q));
    auto f = deliver_and_pop(dbl, q, kPath, make_jpeg(640, 480), 5);
    ASSERT_TRUE(f && f->color);
    for (int y = 0; y < 480; y += 3)
        for (int x = 0; x < 640; x += 3) {
            const glm::u8vec3 c = block_color(x, y);
            expect_near(f->color->rgb.at(x, y), glm::ivec3(c), 3, x, y);
        }
    // A corrupt frame is skipped and counted; the stream goes on.
    auto bad = make_jpeg(640, 480);
    bad.resize(bad.size() / 3);
    ASSERT_TRUE(dbl.wait_for_queued_buffer(kPath, 2000));
    ASSERT_TRUE(dbl.deliver(kPath, bad, 6));
    auto good = deliver_and_pop(dbl, q, kPath, make_jpeg(640, 480), 7);
    ASSERT_TRUE(good);
    EXPECT_EQ(good->color->timestamp_us, 7);
    EXPECT_EQ(source->status().device_errors, 1u);
}

// Many UVC webcams send MJPEG frames without Huffman tables (DHT), relying on the standard ones.
TEST(CaptureV4l2, DecodesMjpegFramesWithoutHuffmanTables) {
    const auto jpeg = make_jpeg(640, 480);
    std::vector<uint8_t> stripped(jpeg.begin(), jpeg.begin() + 2);
    size_t i = 2, removed = 0;
    while (i + 4 <= jpeg.size() && jpeg[i] == 0xFF && jpeg[i + 1] != 0xDA) {
        const size_t length = size_t(jpeg[i + 2]) << 8 | jpeg[i + 3];
        if (jpeg[i + 1] == 0xC4) ++removed;
        else stripped.insert(stripped.end(), jpeg.begin() + long(i), jpeg.begin() + long(i + 2 + length));
        i += 2 + length;
    }
    stripped.insert(stripped.end(), jpeg.begin() + long(i), jpeg.end());
    ASSERT_GE(removed, 1u);
    auto image = decode_mjpeg(stripped.data(), stripped.size(), 640, 480);
    ASSERT_TRUE(image) << image.error().reason;
    // tjCompress2 (without TJFLAG_ACCURATE/optimised coding) writes the standard tables, so the
    // decoder's stand-ins reproduce the frame.
    for (int y = 0; y < 480; y += 5)
        for (int x = 0; x < 640; x += 5) expect_near(image->at(x, y), glm::ivec3(block_color(x, y)), 3, x, y);
}

TEST(CaptureV4l2, DecodesZ16DepthExactly) {
    V4l2DeviceDouble dbl({depth_camera()});
    auto source = open(dbl, "v4l2:/dev/video2?width=640&height=480");
    ASSERT_TRUE(source);
    EXPECT_TRUE(source->info().has_depth);
    EXPECT_FALSE(source->info().has_color);
    FrameQueue q(queue_options_for(source->info()));
    ASSERT_TRUE(source->start(q));
    std::vector<uint8_t> bytes(640 * 480 * 2);
    for (size_t i = 0; i < 640 * 480; ++i) {
        const auto v = uint16_t((i * 40503u) & 0xffff);
        bytes[2 * i] = uint8_t(v & 0xff), bytes[2 * i + 1] = uint8_t(v >> 8);
    }
    auto f = deliver_and_pop(dbl, q, "/dev/video2", bytes, 9);
    ASSERT_TRUE(f && f->depth);
    for (size_t i = 0; i < 640 * 480; ++i) ASSERT_EQ(f->depth->depth.pixels[i], uint16_t((i * 40503u) & 0xffff)) << i;
}

TEST(CaptureV4l2, NonBlockingDqbufAnswersEagainAndPollWaits) {
    V4l2DeviceDouble dbl({webcam()});
    const int fd = dbl.open(kPath, O_RDWR | O_NONBLOCK);
    ASSERT_GE(fd, 0);
    v4l2_requestbuffers req{.count = 2, .type = V4L2_BUF_TYPE_VIDEO_CAPTURE, .memory = V4L2_MEMORY_MMAP};
    ASSERT_EQ(dbl.ioctl(fd, VIDIOC_REQBUFS, &req), 0);
    v4l2_buffer b{.index = 0, .type = V4L2_BUF_TYPE_VIDEO_CAPTURE};
    b.memory = V4L2_MEMORY_MMAP;
    ASSERT_EQ(dbl.ioctl(fd, VIDIOC_QUERYBUF, &b), 0);
    void* p = dbl.mmap(nullptr, b.length, PROT_READ, MAP_SHARED, fd, b.m.offset);
    ASSERT_NE(p, MAP_FAILED);
    ASSERT_EQ(dbl.ioctl(fd, VIDIOC_QBUF, &b), 0);
    EXPECT_EQ(dbl.ioctl(fd, VIDIOC_QBUF, &b), -1);  // already queued
    EXPECT_EQ(errno, EINVAL);
    v4l2_buffer dq{.type = V4L2_BUF_TYPE_VIDEO_CAPTURE};
    dq.memory = V4L2_MEMORY_MMAP;
    EXPECT_EQ(dbl.ioctl(fd, VIDIOC_DQBUF, &dq), -1);  // not streaming
    EXPECT_EQ(errno, EINVAL);
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    ASSERT_EQ(dbl.ioctl(fd, VIDIOC_STREAMON, &type), 0);
    EXPECT_EQ(dbl.ioctl(fd, VIDIOC_DQBUF, &dq), -1);
    EXPECT_EQ(errno, EAGAIN);
    EXPECT_EQ(dbl.observe(kPath).eagain, 1u);
    pollfd pfd{.fd = fd, .events = POLLIN, .revents = 0};
    EXPECT_EQ(dbl.poll(&pfd, 1, 10), 0);  // nothing done yet: times out
    ASSERT_TRUE(dbl.deliver(kPath, std::vector<uint8_t>(16, 7), 42));
    EXPECT_EQ(dbl.poll(&pfd, 1, 1000), 1);
    EXPECT_TRUE(pfd.revents & POLLIN);
    ASSERT_EQ(dbl.ioctl(fd, VIDIOC_DQBUF, &dq), 0);
    EXPECT_EQ(dq.bytesused, 16u);
    EXPECT_EQ(dq.timestamp.tv_usec, 42);
    EXPECT_TRUE(dq.flags & V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC);
    EXPECT_EQ(static_cast<uint8_t*>(p)[15], 7);
    // S_FMT and REQBUFS(0) are refused while buffers are in use, as the spec says.
    v4l2_format fmt{.type = V4L2_BUF_TYPE_VIDEO_CAPTURE};
    EXPECT_EQ(dbl.ioctl(fd, VIDIOC_S_FMT, &fmt), -1);
    EXPECT_EQ(errno, EBUSY);
    ASSERT_EQ(dbl.ioctl(fd, VIDIOC_STREAMOFF, &type), 0);
    v4l2_requestbuffers free_req{.count = 0, .type = V4L2_BUF_TYPE_VIDEO_CAPTURE, .memory = V4L2_MEMORY_MMAP};
    EXPECT_EQ(dbl.ioctl(fd, VIDIOC_REQBUFS, &free_req), -1);  // still mapped
    EXPECT_EQ(errno, EBUSY);
    ASSERT_EQ(dbl.munmap(p, b.length), 0);
    EXPECT_EQ(dbl.ioctl(fd, VIDIOC_REQBUFS, &free_req), 0);
    EXPECT_EQ(dbl.close(fd), 0);
}

TEST(CaptureV4l2, DriverAdjustsFormatsInsteadOfRefusing) {
    V4l2DeviceDouble dbl({webcam()});
    const int fd = dbl.open(kPath, O_RDWR);
    v4l2_format fmt{.type = V4L2_BUF_TYPE_VIDEO_CAPTURE};
    fmt.fmt.pix.pixelformat = V4L2_PIX_FMT_RGB24;  // not offered
    fmt.fmt.pix.width = 10000;
    fmt.fmt.pix.height = 10000;
    ASSERT_EQ(dbl.ioctl(fd, VIDIOC_S_FMT, &fmt), 0);
    EXPECT_EQ(fmt.fmt.pix.pixelformat, uint32_t(V4L2_PIX_FMT_MJPEG));  // the first format
    EXPECT_EQ(fmt.fmt.pix.width, 1280u);
    v4l2_fmtdesc d{.index = 3, .type = V4L2_BUF_TYPE_VIDEO_CAPTURE};
    EXPECT_EQ(dbl.ioctl(fd, VIDIOC_ENUM_FMT, &d), -1);
    EXPECT_EQ(errno, EINVAL);
    EXPECT_EQ(dbl.ioctl(fd, 0xdeadbeef, &d), -1);
    EXPECT_EQ(errno, ENOTTY);
    dbl.close(fd);
}

TEST(CaptureV4l2, UnsupportedPixelFormatIsRefusedNamingIt) {
    V4l2DoubleDevice only_rgb = webcam();
    only_rgb.formats = {{V4L2_PIX_FMT_RGB24, "RGB3", {{640, 480}}, {30}}};
    V4l2DeviceDouble dbl({only_rgb});
    auto source = open_v4l2_source(*parse_source_spec("v4l2:/dev/video0"), dbl, {});
    ASSERT_FALSE(source);
    EXPECT_NE(source.error().reason.find("v4l2:/dev/video0: no supported pixel format: the device lists RGB3"), std::string::npos)
        << source.error().reason;
    auto asked = open_v4l2_source(*parse_source_spec("v4l2:/dev/video0?format=yuyv"), dbl, {});
    ASSERT_FALSE(asked);
    EXPECT_NE(asked.error().reason.find("does not offer pixel format YUYV"), std::string::npos) << asked.error().reason;
    auto unknown = open_v4l2_source(*parse_source_spec("v4l2:/dev/video0?format=h264"), dbl, {});
    ASSERT_FALSE(unknown);
    EXPECT_NE(unknown.error().reason.find("unsupported pixel format 'h264'"), std::string::npos);
}

TEST(CaptureV4l2, MissingAndNonCaptureNodesAreRefused) {
    V4l2DoubleDevice meta = webcam();
    meta.path = "/dev/video1";
    meta.video_capture = false;
    V4l2DeviceDouble dbl({meta});
    auto missing = open_v4l2_source(*parse_source_spec("v4l2:/dev/video0"), dbl, {});
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().reason.find("v4l2:/dev/video0: cannot open"), std::string::npos) << missing.error().reason;
    auto node = open_v4l2_source(*parse_source_spec("v4l2:/dev/video1"), dbl, {});
    ASSERT_FALSE(node);
    EXPECT_NE(node.error().reason.find("not a video capture node"), std::string::npos) << node.error().reason;
    EXPECT_EQ(dbl.observe("/dev/video1").open_handles, 0);
}

TEST(CaptureV4l2, UnplugGivesEnodevThenReconnects) {
    V4l2DeviceDouble dbl({webcam()});
    auto source = open(dbl, "v4l2:/dev/video0?format=yuyv", /*attempts=*/50);
    ASSERT_TRUE(source);
    FrameQueue q(queue_options_for(source->info()));
    ASSERT_TRUE(source->start(q));
    const auto bytes = make_yuyv(640, 480);
    ASSERT_TRUE(deliver_and_pop(dbl, q, kPath, bytes, 1));
    dbl.unplug(kPath);
    for (int i = 0; i < 200 && source->status().state != SourceState::reconnecting; ++i) std::this_thread::sleep_for(5ms);
    const SourceStatus lost = source->status();
    EXPECT_EQ(lost.state, SourceState::reconnecting);
    EXPECT_NE(lost.error.find("No such device"), std::string::npos) << lost.error;
    dbl.replug(kPath);
    auto f = deliver_and_pop(dbl, q, kPath, bytes, 2);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->color->timestamp_us, 2);
    EXPECT_EQ(source->status().reconnects, 1u);
    EXPECT_EQ(source->status().state, SourceState::running);
    EXPECT_EQ(dbl.observe(kPath).pixelformat, uint32_t(V4L2_PIX_FMT_YUYV));  // same format renegotiated
}

TEST(CaptureV4l2, DeviceThatStaysGoneFailsClearly) {
    V4l2DeviceDouble dbl({webcam()});
    auto source = open(dbl, "v4l2:/dev/video0", /*attempts=*/3);
    ASSERT_TRUE(source);
    FrameQueue q(queue_options_for(source->info()));
    ASSERT_TRUE(source->start(q));
    dbl.unplug(kPath);
    EXPECT_FALSE(q.pop(3000ms));
    ASSERT_TRUE(q.closed());
    EXPECT_TRUE(q.closed_with_error());
    EXPECT_NE(q.closed_reason().find("v4l2:/dev/video0: device disconnected"), std::string::npos) << q.closed_reason();
    EXPECT_NE(q.closed_reason().find("3 reconnect attempts failed"), std::string::npos) << q.closed_reason();
    EXPECT_EQ(source->status().state, SourceState::failed);
}

// headon record's core: a device that disappears mid-stream leaves a valid sequence of the frames
// recorded before, and says it was lost.
TEST(CaptureV4l2, RecordingKeepsFramesWhenTheDeviceDisappears) {
    test::TempDir dir("headon_capture_v4l2_record");
    V4l2DeviceDouble dbl({webcam()});
    auto source = open(dbl, "v4l2:/dev/video0?format=yuyv&width=320&height=240", /*attempts=*/2);
    ASSERT_TRUE(source);
    std::atomic<uint64_t> written{0};
    std::thread camera([&] {
        const auto bytes = make_yuyv(320, 240);
        for (int i = 0; i < 5; ++i) {
            dbl.wait_for_queued_buffer(kPath, 2000);
            dbl.deliver(kPath, bytes, 1'000'000 + i * 33'333);
            for (int k = 0; k < 400 && written.load() <= uint64_t(i); ++k) std::this_thread::sleep_for(5ms);
        }
        dbl.unplug(kPath);
    });
    auto result = record_sequence(*source, dir.path() / "rec", {.frames = 100, .progress = [&](uint64_t n, const FrameQueueStats&) { written = n; }});
    camera.join();
    ASSERT_TRUE(result) << result.error().reason;
    EXPECT_TRUE(result->device_lost);
    EXPECT_EQ(result->frames, 5u);
    EXPECT_NE(result->end_reason.find("device disconnected"), std::string::npos) << result->end_reason;
    auto sequence = io::open_sequence(dir.path() / "rec");
    ASSERT_TRUE(sequence) << sequence.error().reason;
    ASSERT_EQ(sequence->frames.size(), 5u);
    EXPECT_EQ(sequence->frames[4].timestamp_us, 1'000'000 + 4 * 33'333);
    EXPECT_EQ(sequence->info.color->width, 320);
}

TEST(CaptureV4l2, EnumerationListsCapabilitiesFormatsAndModes) {
    V4l2DoubleDevice meta = webcam();
    meta.path = "/dev/video1";
    meta.video_capture = false;
    V4l2DeviceDouble dbl({webcam(), meta, depth_camera()});
    auto devices = enumerate_v4l2(dbl);
    ASSERT_EQ(devices.size(), 3u);
    EXPECT_EQ(devices[0].path, "/dev/video0");
    EXPECT_TRUE(devices[0].capture);
    ASSERT_EQ(devices[0].formats.size(), 3u);
    EXPECT_EQ(devices[0].formats[1].modes.front(), "640x480@30,15,5");
    EXPECT_FALSE(devices[1].capture);
    EXPECT_EQ(devices[2].formats[0].pixelformat, uint32_t(V4L2_PIX_FMT_Z16));
    EXPECT_TRUE(devices[2].formats[0].supported);
}

TEST(CaptureV4l2, DecodersRefuseShortBuffers) {
    std::vector<uint8_t> small(100);
    auto yuyv = decode_yuyv(small.data(), small.size(), 640, 480, 1280);
    ASSERT_FALSE(yuyv);
    EXPECT_NE(yuyv.error().reason.find("YUYV: buffer of 100 bytes is too small"), std::string::npos);
    EXPECT_FALSE(decode_nv12(small.data(), small.size(), 640, 480, 640));
    EXPECT_FALSE(decode_z16(small.data(), small.size(), 640, 480, 1280));
    auto jpeg = decode_mjpeg(small.data(), small.size(), 640, 480);
    ASSERT_FALSE(jpeg);
    EXPECT_NE(jpeg.error().reason.find("SOI"), std::string::npos);
    const auto other_size = make_jpeg(320, 240);
    auto wrong = decode_mjpeg(other_size.data(), other_size.size(), 640, 480);
    ASSERT_FALSE(wrong);
    EXPECT_NE(wrong.error().reason.find("320x240"), std::string::npos);
}

}  // namespace
}  // namespace headon::capture
