#pragma once
// An in-process V4L2 capture device behind the system-call seam (v4l2_syscalls.h), so the V4L2
// source is tested against the behaviour the V4L2 specification (the kernel's "Video for Linux
// API", chapters "Video Capture Interface", "Streaming I/O (Memory Mapping)" and the ioctl pages)
// prescribes, without a kernel driver. What it implements, as the spec says a driver must:
//  - VIDIOC_QUERYCAP: capabilities with V4L2_CAP_DEVICE_CAPS, device_caps VIDEO_CAPTURE|STREAMING
//    (or META_CAPTURE for a node that is not a camera, like UVC's metadata nodes).
//  - VIDIOC_ENUM_FMT / ENUM_FRAMESIZES / ENUM_FRAMEINTERVALS: discrete lists, EINVAL past the end.
//  - VIDIOC_S_FMT / TRY_FMT / G_FMT: never EINVAL for an unsupported format or size — the driver
//    ADJUSTS (first format, nearest size) and the application must check what it got; bytesperline
//    and sizeimage filled in; EBUSY once buffers are allocated.
//  - VIDIOC_S_PARM / G_PARM: timeperframe adjusted to the nearest supported interval.
//  - VIDIOC_REQBUFS (MMAP only; count adjusted to [2, max]; 0 frees, EBUSY while mapped or
//    streaming; the first file handle to allocate owns the queue, others get EBUSY),
//    VIDIOC_QUERYBUF (m.offset, length), mmap (MAP_SHARED at a QUERYBUF offset), VIDIOC_QBUF,
//    VIDIOC_DQBUF (blocking, or EAGAIN with O_NONBLOCK when no buffer is done), STREAMON/STREAMOFF
//    (STREAMOFF returns every buffer to the application), poll (POLLIN when a buffer is done,
//    POLLERR when not streaming).
//  - Unplugging: every ioctl and DQBUF on an open handle fails with ENODEV, poll reports
//    POLLERR|POLLHUP, open fails with ENOENT (the node is gone); mappings stay valid until munmap
//    (as the kernel keeps the pages). replug() makes a fresh device at the same path.
//  - Driver timestamps: the time given to deliver(), flag V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC; the
//    sequence counter counts every frame the device produced, including frames dropped because no
//    buffer was queued (so the application sees the gap, as with a real driver).
// Frames are produced by the test calling deliver() with the bytes of one frame.
#include <linux/videodev2.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/capture/v4l2_syscalls.h"

namespace headon::capture {

struct V4l2DoubleFormat {
    uint32_t pixelformat = V4L2_PIX_FMT_YUYV;
    std::string description = "YUYV 4:2:2";
    std::vector<std::pair<uint32_t, uint32_t>> sizes = {{640, 480}};
    std::vector<uint32_t> fps = {30, 15};  // frame intervals 1/fps
};

struct V4l2DoubleDevice {
    std::string path = "/dev/video0";
    std::string card = "HeadOn V4L2 device double";
    std::string bus_info = "usb-double-1";
    bool video_capture = true;  // false: a metadata node (META_CAPTURE only)
    std::vector<V4l2DoubleFormat> formats = {V4l2DoubleFormat{}};
    uint32_t max_buffers = 8;
};

class V4l2DeviceDouble final : public V4l2Syscalls {
public:
    explicit V4l2DeviceDouble(std::vector<V4l2DoubleDevice> devices);
    ~V4l2DeviceDouble() override;

    // --- the seam ---
    int open(const char* path, int flags) override;
    int close(int fd) override;
    int ioctl(int fd, unsigned long request, void* arg) override;
    void* mmap(void* addr, size_t length, int prot, int flags, int fd, off_t offset) override;
    int munmap(void* addr, size_t length) override;
    int poll(struct pollfd* fds, nfds_t nfds, int timeout_ms) override;
    std::vector<std::string> list_devices() override;

    // --- the test's side ---
    // The device produces one frame: the oldest queued buffer is filled with `bytes` (truncated to
    // the buffer length) and becomes done. False when the device is not streaming or no buffer is
    // queued (the frame is dropped, the sequence counter still advances).
    bool deliver(const std::string& path, const std::vector<uint8_t>& bytes, int64_t timestamp_us);
    // Blocks until the device has a queued buffer (the application is ready for a frame) or the
    // timeout passes; false on timeout.
    bool wait_for_queued_buffer(const std::string& path, int timeout_ms);
    void unplug(const std::string& path);
    void replug(const std::string& path);

    struct Observed {
        bool present = false, streaming = false;
        uint32_t pixelformat = 0, width = 0, height = 0, fps_numerator = 0, fps_denominator = 0;
        uint32_t buffers = 0, mapped = 0, queued = 0, done = 0;
        int open_handles = 0;
        uint64_t produced = 0, dropped_no_buffer = 0;
        uint64_t eagain = 0;  // non-blocking DQBUFs answered EAGAIN
    };
    Observed observe(const std::string& path) const;

private:
    struct Buffer;
    struct Device;
    struct Handle {
        std::shared_ptr<Device> device;
        bool nonblocking = false;
    };
    int fail(int error) const;
    int do_ioctl(int caller, Handle& handle, unsigned long request, void* arg, std::unique_lock<std::mutex>& lock);
    std::shared_ptr<Device> find(const std::string& path) const;

    mutable std::mutex m_mutex;
    std::condition_variable m_changed;
    std::map<std::string, V4l2DoubleDevice> m_configs;
    std::map<std::string, std::shared_ptr<Device>> m_devices;  // present devices by path
    std::map<int, Handle> m_handles;
    struct Mapping {
        std::shared_ptr<Device> device;
        uint32_t buffer;
        size_t length;
    };
    std::map<void*, Mapping> m_mappings;
    int m_next_fd = 100;
};

}  // namespace headon::capture
