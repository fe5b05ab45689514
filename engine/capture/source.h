#pragma once
// Live and recorded capture sources behind one interface (docs/capture.md, "Sources").
//
// A source is named by a string (parse_source_spec):
//   v4l2:/dev/video0[?format=yuyv|mjpeg|nv12|z16&width=W&height=H&fps=F]  a UVC/V4L2 camera
//   kinect:0                                   Kinect v1 through libfreenect (colour + depth)
//   openni:0                                   OpenNI2 (Asus Xtion, Orbbec) colour + depth
//   file:DIR[?pace=realtime|fast&loop=1]       a sequence folder (engine/io/sequence.h)
//   file:CLIP.mp4[?pace=...]                   a video file (colour only)
// Every source runs its own capture thread between start() and stop() and hands each frame to a
// FrameQueue (frame_queue.h), which pairs colour and depth and keeps only the latest frames, so a
// slow consumer never stalls a camera. Frames carry a timestamp (the driver's or the file's, in
// microseconds, monotonic per stream) and the host steady-clock time they arrived at, from which
// capture-to-GPU latency is measured (`headon bench --capture`).
//
// Nothing here throws. Errors name the device or file ("v4l2:/dev/video0: VIDIOC_DQBUF: No such
// device (unplugged?)").
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <glm/ext/matrix_double4x4.hpp>
#include <glm/ext/vector_uint3_sized.hpp>

#include "engine/util/camera.h"
#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::capture {

class FrameQueue;

// Host steady clock in microseconds (the clock `arrival_us` and latencies use).
int64_t steady_now_us();

// One image from one stream, as the capture thread hands it over.
struct ColorFrame {
    int64_t timestamp_us = 0;   // device/driver/file time; monotonic within the stream
    int64_t arrival_us = 0;     // steady_now_us() when the source obtained the frame (before decoding)
    uint64_t sequence = 0;      // the source's frame counter for this stream (gaps = frames the device dropped)
    uint32_t device_timestamp = 0;  // the device's own counter where it has one (libfreenect), else 0
    Image<glm::u8vec3> rgb;
};

struct DepthFrame {
    int64_t timestamp_us = 0;
    int64_t arrival_us = 0;
    uint64_t sequence = 0;
    uint32_t device_timestamp = 0;
    Image<uint16_t> depth;      // SourceInfo::depth_unit_m metres per unit, 0 = invalid
};

// What a source delivers. Calibrations are optional: a webcam knows no intrinsics.
struct SourceInfo {
    std::string spec;           // the string it was opened with
    std::string sensor;         // human-readable, e.g. "Microsoft Kinect v1 (libfreenect)"
    bool has_color = false, has_depth = false;
    int color_width = 0, color_height = 0;
    int depth_width = 0, depth_height = 0;
    double depth_unit_m = 0.001;
    double nominal_fps = 30.0;  // what was negotiated
    int64_t pair_gap_us = 16'667;  // colour and depth of one frame are at most this far apart
    std::optional<Intrinsics> color_intrinsics, depth_intrinsics;  // engine convention (+0.5 centres)
    std::optional<glm::dmat4> depth_to_color;
    bool depth_registered_to_color = false;  // depth pixels already lie in the colour camera
    std::string notes;          // what was negotiated, where intrinsics came from (goes to provenance)
};

enum class SourceState {
    idle,         // opened, not started
    running,
    reconnecting, // the device went away; the source is trying to open it again
    ended,        // a file source reached its end (not an error)
    failed,       // gave up: `error` says why
};

struct SourceStatus {
    SourceState state = SourceState::idle;
    std::string error;          // set in failed and reconnecting
    uint64_t color_frames = 0, depth_frames = 0;  // handed to the queue
    uint64_t device_errors = 0; // failed reads the source survived (corrupt MJPEG, short buffers)
    uint64_t reconnects = 0;    // successful re-opens after the device went away
};

const char* state_name(SourceState state);

class CaptureSource {
public:
    virtual ~CaptureSource() = default;
    virtual const SourceInfo& info() const = 0;
    // Starts the capture thread, which pushes into `queue` until stop(), the end of a file, or a
    // failure; at the end it closes the queue with the reason, so a consumer waiting on it wakes.
    // The queue must outlive the source's thread (stop() joins it).
    virtual Result<void> start(FrameQueue& queue) = 0;
    virtual void stop() = 0;
    virtual SourceStatus status() const = 0;
};

// A parsed source name: kind ("v4l2", "kinect", "openni", "file"), the location (device path,
// index or folder) and ?key=value options.
struct SourceSpec {
    std::string kind;
    std::string location;
    std::map<std::string, std::string> options;
};

// Errors: no "kind:", an unknown kind, an empty location, a malformed option.
Result<SourceSpec> parse_source_spec(const std::string& text);

// Options that do not belong in the name.
struct SourceOpenOptions {
    int reconnect_attempts = 10;     // live sources: re-opens tried after the device goes away
    int reconnect_interval_ms = 500;
};

// Opens (negotiates with) the device or file but starts nothing. Errors name the device: no such
// device, not a capture device, no supported pixel format, an unknown option or an absurd value
// (width 0, fps 10000), a library built without the source.
Result<std::unique_ptr<CaptureSource>> open_source(const std::string& spec, const SourceOpenOptions& options = {});

// Helpers the sources share for the ?key=value options: every option must be known.
Result<void> check_known_options(const SourceSpec& spec, std::initializer_list<const char*> known);
Result<int> int_option(const SourceSpec& spec, const std::string& key, int fallback, int min_value, int max_value);

}  // namespace headon::capture
