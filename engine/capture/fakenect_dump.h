#pragma once
// Writes a fakenect recording (the format Debian's libfreenect-bin `fakenect-record` writes and its
// fakenect playback library reads, libfreenect 0.5.3) from real Kinect v1 frames on disk, so the
// Kinect source can be tested through the real libfreenect API without a Kinect:
//   DIR/INDEX.txt                     one file name per line, in playback order
//   DIR/d-<time_s>-<timestamp>-<n>.pgm  "P5 640 480 65535\n" + 640·480 native uint16: raw 11-bit
//                                     depth as FREENECT_DEPTH_11BIT delivers it (2047 = none)
//   DIR/r-<time_s>-<timestamp>-<n>.ppm  "P6 640 480 255\n" + 640·480·3 bytes RGB (FREENECT_VIDEO_RGB)
// fakenect parses "%c-%lf-%u-…": <time_s> is the recording time (it sleeps to reproduce the gaps
// between lines), <timestamp> the device counter it hands to the callbacks. Here <time_s> is
// 1 + the frame's time in seconds and <timestamp> the frame's time in microseconds (mod 2³²), so a
// test can tell which frame arrived. Millimetre depth becomes raw values through kinect_depth.h
// (the inverse of what the Kinect source applies); depths outside the model's range become 2047.
// fakenect 0.5.3 plays only FREENECT_DEPTH_11BIT and FREENECT_VIDEO_RGB, and has no registration
// data (device.json came later), so registered depth cannot be played back.
#include <cstddef>
#include <filesystem>

#include "engine/util/result.h"

namespace headon::capture {

struct FakenectDumpOptions {
    size_t max_frames = 0;  // 0: all
};

struct FakenectDumpStats {
    size_t frames = 0;
    size_t depth_pixels = 0, depth_pixels_out_of_range = 0;  // valid mm pixels that became 2047
};

// `source`: anything open_rgbd_source reads (a sequence folder or the 7-Scenes layout) with 640×480
// colour and depth. `out` must not exist or be empty; INDEX.txt is written last. Errors name the
// file: unreadable frames, sizes other than 640×480, a non-empty output folder.
Result<FakenectDumpStats> write_fakenect_dump(const std::filesystem::path& source, const std::filesystem::path& out,
                                              const FakenectDumpOptions& options = {});

}  // namespace headon::capture
