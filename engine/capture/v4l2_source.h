#pragma once
// v4l2:/dev/videoN — a V4L2 capture device (UVC webcams; UVC depth cameras such as Intel
// RealSense expose depth as Z16), through the system-call seam (v4l2_syscalls.h).
//
// Negotiation: QUERYCAP (must be VIDEO_CAPTURE with STREAMING), ENUM_FMT, then the pixel format
// asked for (?format=yuyv|mjpeg|nv12|z16) or the first the device lists among those, in the order
// YUYV, NV12, MJPEG, Z16; ENUM_FRAMESIZES for the size nearest ?width= ?height= (640×480) and
// ENUM_FRAMEINTERVALS for the rate nearest ?fps= (30); S_FMT, whose answer is checked (a driver
// adjusts instead of refusing: a format other than the one asked for is an error naming both),
// S_PARM. Streaming: REQBUFS (4 MMAP buffers), QUERYBUF + mmap each, QBUF all, STREAMON; the
// capture thread polls, DQBUFs (non-blocking: EAGAIN means "not yet"), decodes (pixel_decode.h),
// re-queues. Timestamps are the driver's (CLOCK_MONOTONIC, the steady clock here) when the
// buffer says TIMESTAMP_MONOTONIC, else the arrival time. A frame that fails to decode (corrupt
// MJPEG, short buffer) is skipped and counted in SourceStatus::device_errors.
//
// Unplugging (ENODEV, POLLERR|POLLHUP): the source unmaps and closes, reports `reconnecting` with
// the reason, and tries to open the device again every reconnect_interval_ms, up to
// reconnect_attempts times, insisting on the same format and size; then it resumes (reconnects
// counts it) or fails and closes the queue with the reason.
#include <memory>
#include <string>
#include <vector>

#include "engine/capture/source.h"
#include "engine/capture/v4l2_syscalls.h"

namespace headon::capture {

// `sys` must outlive the source.
Result<std::unique_ptr<CaptureSource>> open_v4l2_source(const SourceSpec& spec, V4l2Syscalls& sys,
                                                        const SourceOpenOptions& options);

// What enumeration finds on one node, for `headon devices`.
struct V4l2FormatInfo {
    uint32_t pixelformat = 0;
    std::string description;
    bool supported = false;  // a format this source decodes
    std::vector<std::string> modes;  // "640x480@30,15"
};

struct V4l2DeviceInfo {
    std::string path, card, driver, bus_info;
    bool capture = false;  // VIDEO_CAPTURE with STREAMING
    std::vector<V4l2FormatInfo> formats;
    std::string error;     // why it could not be queried (permissions, not a V4L2 node)
};

std::vector<V4l2DeviceInfo> enumerate_v4l2(V4l2Syscalls& sys);

}  // namespace headon::capture
