#include "engine/capture/v4l2_source.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "engine/capture/frame_queue.h"
#include "engine/capture/pixel_decode.h"
#include "engine/capture/threaded_source.h"

namespace headon::capture {
namespace {

constexpr uint32_t kPreferred[] = {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_NV12, V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_Z16};

bool decodable(uint32_t fourcc) { return std::find(std::begin(kPreferred), std::end(kPreferred), fourcc) != std::end(kPreferred); }

std::string errno_text(int e) {
    return std::string(std::strerror(e)) + (e == ENODEV ? " (unplugged?)" : e == EACCES ? " (permission: is the user in group 'video'?)" : "");
}

struct Request {
    uint32_t fourcc = 0;  // 0: the first decodable one in kPreferred order
    uint32_t width = 640, height = 480, fps = 30;
};

struct Negotiated {
    uint32_t fourcc = 0, width = 0, height = 0, stride = 0, sizeimage = 0;
    uint32_t fps_num = 1, fps_den = 30;
    double fps() const { return fps_num ? double(fps_den) / double(fps_num) : 0; }
};

// Errors from a session carry the errno so the source can tell "gone" from "broken".
struct SessionError {
    std::string reason;
    int error = 0;
};

// One open, streaming device: negotiation in open(), buffers unmapped and the fd closed on
// destruction.
class Session {
public:
    Session(V4l2Syscalls& sys, std::string name) : m_sys(sys), m_name(std::move(name)) {}
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;
    ~Session() { shutdown(); }

    // Opens, checks capabilities, negotiates and starts streaming. `require` (after a reconnect):
    // the format and size must equal the first session's.
    bool open(const std::string& path, const Request& request, const Negotiated* require, SessionError& err) {
        m_fd = m_sys.open(path.c_str(), O_RDWR | O_NONBLOCK);
        if (m_fd < 0) return fail(err, "cannot open: " + errno_text(errno), errno);
        v4l2_capability cap{};
        if (xioctl(m_sys, m_fd, VIDIOC_QUERYCAP, &cap) < 0)
            return fail(err, "VIDIOC_QUERYCAP: " + errno_text(errno) + "; not a V4L2 device", errno);
        m_card = reinterpret_cast<const char*>(cap.card);
        const uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
        if (!(caps & V4L2_CAP_VIDEO_CAPTURE))
            return fail(err, "'" + m_card + "' is not a video capture node (no V4L2_CAP_VIDEO_CAPTURE; a metadata or output node?)", EINVAL);
        if (!(caps & V4L2_CAP_STREAMING)) return fail(err, "'" + m_card + "' does not support streaming I/O", EINVAL);

        std::vector<uint32_t> formats;
        for (v4l2_fmtdesc d{.index = 0, .type = V4L2_BUF_TYPE_VIDEO_CAPTURE}; xioctl(m_sys, m_fd, VIDIOC_ENUM_FMT, &d) == 0; ++d.index)
            formats.push_back(d.pixelformat);
        uint32_t fourcc = require ? require->fourcc : request.fourcc;
        std::string listed;
        for (uint32_t f : formats) listed += (listed.empty() ? "" : ", ") + fourcc_name(f);
        if (fourcc) {
            if (std::find(formats.begin(), formats.end(), fourcc) == formats.end())
                return fail(err, "the device does not offer pixel format " + fourcc_name(fourcc) + " (it lists: " + listed + ")", EINVAL);
        } else {
            for (uint32_t f : kPreferred)
                if (!fourcc && std::find(formats.begin(), formats.end(), f) != formats.end()) fourcc = f;
            if (!fourcc)
                return fail(err, "no supported pixel format: the device lists " + (listed.empty() ? std::string("none") : listed) +
                                     "; HeadOn decodes YUYV, NV12, MJPG and Z16", EINVAL);
        }

        // The discrete size nearest to the request (stepwise/continuous: the request itself).
        uint32_t width = require ? require->width : request.width, height = require ? require->height : request.height;
        uint64_t best = UINT64_MAX;
        for (v4l2_frmsizeenum s{.index = 0, .pixel_format = fourcc}; xioctl(m_sys, m_fd, VIDIOC_ENUM_FRAMESIZES, &s) == 0; ++s.index) {
            if (s.type != V4L2_FRMSIZE_TYPE_DISCRETE) break;
            const int64_t dw = int64_t(s.discrete.width) - request.width, dh = int64_t(s.discrete.height) - request.height;
            if (uint64_t(dw * dw + dh * dh) < best && !require)
                best = uint64_t(dw * dw + dh * dh), width = s.discrete.width, height = s.discrete.height;
        }
        v4l2_format fmt{};
        fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        fmt.fmt.pix.width = width;
        fmt.fmt.pix.height = height;
        fmt.fmt.pix.pixelformat = fourcc;
        fmt.fmt.pix.field = V4L2_FIELD_NONE;
        if (xioctl(m_sys, m_fd, VIDIOC_S_FMT, &fmt) < 0) return fail(err, "VIDIOC_S_FMT: " + errno_text(errno), errno);
        if (fmt.fmt.pix.pixelformat != fourcc)
            return fail(err, "asked for pixel format " + fourcc_name(fourcc) + ", the driver set " +
                                 fourcc_name(fmt.fmt.pix.pixelformat) + " (unsupported pixel format)", EINVAL);
        if (require && (fmt.fmt.pix.width != require->width || fmt.fmt.pix.height != require->height))
            return fail(err, "after reconnecting the device gives " + std::to_string(fmt.fmt.pix.width) + "x" +
                                 std::to_string(fmt.fmt.pix.height) + ", not the " + std::to_string(require->width) + "x" +
                                 std::to_string(require->height) + " it streamed before", EINVAL);
        m_neg.fourcc = fourcc;
        m_neg.width = fmt.fmt.pix.width;
        m_neg.height = fmt.fmt.pix.height;
        m_neg.stride = fmt.fmt.pix.bytesperline;
        m_neg.sizeimage = fmt.fmt.pix.sizeimage;
        if (m_neg.width == 0 || m_neg.height == 0) return fail(err, "the driver set an empty image size", EINVAL);
        if (fourcc != V4L2_PIX_FMT_MJPEG) {
            const uint32_t min_stride = fourcc == V4L2_PIX_FMT_NV12 ? m_neg.width : m_neg.width * 2;
            if (m_neg.stride < min_stride) m_neg.stride = min_stride;  // drivers may leave it 0
        }

        // Frame rate: the listed interval nearest the request.
        const uint32_t want_fps = require ? uint32_t(std::lround(require->fps())) : request.fps;
        uint32_t num = 1, den = want_fps;
        double best_gap = 1e18;
        for (v4l2_frmivalenum iv{.index = 0, .pixel_format = fourcc, .width = m_neg.width, .height = m_neg.height};
             xioctl(m_sys, m_fd, VIDIOC_ENUM_FRAMEINTERVALS, &iv) == 0; ++iv.index) {
            if (iv.type != V4L2_FRMIVAL_TYPE_DISCRETE || iv.discrete.numerator == 0) break;
            const double fps = double(iv.discrete.denominator) / double(iv.discrete.numerator);
            if (std::abs(fps - want_fps) < best_gap) best_gap = std::abs(fps - want_fps), num = iv.discrete.numerator, den = iv.discrete.denominator;
        }
        v4l2_streamparm parm{};
        parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        parm.parm.capture.timeperframe = {num, den};
        if (xioctl(m_sys, m_fd, VIDIOC_S_PARM, &parm) == 0 && parm.parm.capture.timeperframe.numerator) {
            m_neg.fps_num = parm.parm.capture.timeperframe.numerator;
            m_neg.fps_den = parm.parm.capture.timeperframe.denominator;
        } else {
            m_neg.fps_num = num, m_neg.fps_den = den;  // the driver cannot set it; assume the listed one
        }

        v4l2_requestbuffers req{};
        req.count = 4;
        req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        req.memory = V4L2_MEMORY_MMAP;
        if (xioctl(m_sys, m_fd, VIDIOC_REQBUFS, &req) < 0) return fail(err, "VIDIOC_REQBUFS: " + errno_text(errno), errno);
        if (req.count < 2) return fail(err, "VIDIOC_REQBUFS gave " + std::to_string(req.count) + " buffers (need 2)", ENOMEM);
        m_requested = true;
        for (uint32_t i = 0; i < req.count; ++i) {
            v4l2_buffer b{};
            b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
            b.memory = V4L2_MEMORY_MMAP;
            b.index = i;
            if (xioctl(m_sys, m_fd, VIDIOC_QUERYBUF, &b) < 0) return fail(err, "VIDIOC_QUERYBUF: " + errno_text(errno), errno);
            void* p = m_sys.mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, m_fd, off_t(b.m.offset));
            if (p == MAP_FAILED) return fail(err, "mmap of buffer " + std::to_string(i) + ": " + errno_text(errno), errno);
            m_buffers.push_back({p, b.length});
        }
        for (uint32_t i = 0; i < m_buffers.size(); ++i)
            if (!queue(i, err)) return false;
        int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        if (xioctl(m_sys, m_fd, VIDIOC_STREAMON, &type) < 0) return fail(err, "VIDIOC_STREAMON: " + errno_text(errno), errno);
        m_streaming = true;
        return true;
    }

    bool queue(uint32_t index, SessionError& err) {
        v4l2_buffer b{};
        b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        b.memory = V4L2_MEMORY_MMAP;
        b.index = index;
        if (xioctl(m_sys, m_fd, VIDIOC_QBUF, &b) < 0) return fail(err, "VIDIOC_QBUF: " + errno_text(errno), errno);
        return true;
    }

    struct Dequeued {
        uint32_t index = 0, bytesused = 0, sequence = 0;
        int64_t timestamp_us = 0, arrival_us = 0;
    };
    // 1: a frame; 0: nothing within the timeout; -1: error (err set).
    int next(int timeout_ms, Dequeued& out, SessionError& err) {
        pollfd p{.fd = m_fd, .events = POLLIN, .revents = 0};
        const int r = m_sys.poll(&p, 1, timeout_ms);
        if (r < 0) {
            if (errno == EINTR) return 0;
            return fail(err, "poll: " + errno_text(errno), errno) ? 0 : -1;
        }
        if (r == 0) return 0;
        v4l2_buffer b{};
        b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        b.memory = V4L2_MEMORY_MMAP;
        if (xioctl(m_sys, m_fd, VIDIOC_DQBUF, &b) < 0) {
            if (errno == EAGAIN) {
                if (p.revents & (POLLERR | POLLHUP)) return fail(err, "poll reports an error and no buffer is done", ENODEV) ? 0 : -1;
                return 0;  // woken without a done buffer: try again
            }
            return fail(err, "VIDIOC_DQBUF: " + errno_text(errno), errno) ? 0 : -1;
        }
        out.arrival_us = steady_now_us();
        out.index = b.index;
        out.bytesused = b.bytesused;
        out.sequence = b.sequence;
        const bool monotonic = (b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
        out.timestamp_us = monotonic ? int64_t(b.timestamp.tv_sec) * 1'000'000 + b.timestamp.tv_usec : out.arrival_us;
        if (b.index >= m_buffers.size()) return fail(err, "VIDIOC_DQBUF returned buffer index " + std::to_string(b.index) + " of " + std::to_string(m_buffers.size()), EIO) ? 0 : -1;
        return 1;
    }

    const uint8_t* data(uint32_t index) const { return static_cast<const uint8_t*>(m_buffers[index].first); }
    size_t length(uint32_t index) const { return m_buffers[index].second; }
    const Negotiated& negotiated() const { return m_neg; }
    const std::string& card() const { return m_card; }

    void shutdown() {
        if (m_fd < 0) return;
        if (m_streaming) {
            int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
            xioctl(m_sys, m_fd, VIDIOC_STREAMOFF, &type);  // fails with ENODEV once unplugged; nothing to do then
            m_streaming = false;
        }
        for (auto& [p, len] : m_buffers) m_sys.munmap(p, len);
        m_buffers.clear();
        if (m_requested) {
            v4l2_requestbuffers req{};
            req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
            req.memory = V4L2_MEMORY_MMAP;
            xioctl(m_sys, m_fd, VIDIOC_REQBUFS, &req);
            m_requested = false;
        }
        m_sys.close(m_fd);
        m_fd = -1;
    }

private:
    bool fail(SessionError& err, const std::string& reason, int e) {
        err.reason = reason;
        err.error = e;
        return false;
    }

    V4l2Syscalls& m_sys;
    std::string m_name;
    int m_fd = -1;
    std::string m_card;
    Negotiated m_neg;
    std::vector<std::pair<void*, size_t>> m_buffers;
    bool m_requested = false, m_streaming = false;
};

class V4l2Source final : public ThreadedSource {
public:
    V4l2Source(V4l2Syscalls& sys, std::string path, Request request, SourceOpenOptions options, SourceInfo info,
               std::unique_ptr<Session> session)
        : ThreadedSource(std::move(info), options), m_sys(sys), m_path(std::move(path)), m_request(request),
          m_session(std::move(session)), m_negotiated(m_session->negotiated()) {}
    ~V4l2Source() override { stop(); }

private:
    Result<void> before_start() override {
        if (!m_session) return make_error(info().spec + ": the device is closed");
        return {};
    }

    // Decodes buffer `d` and hands it to the queue; a frame that does not decode is counted. The
    // counters go up before the push, so a consumer that has popped a frame sees it counted.
    void deliver(const Session::Dequeued& d) {
        const uint8_t* bytes = m_session->data(d.index);
        const size_t size = std::min<size_t>(d.bytesused, m_session->length(d.index));
        const Negotiated& n = m_negotiated;
        const int w = int(n.width), h = int(n.height);
        const bool is_depth = n.fourcc == V4L2_PIX_FMT_Z16;
        auto count = [&](bool ok) {
            if (ok) frame_delivered();
            update_status([&](SourceStatus& s) { ++(!ok ? s.device_errors : is_depth ? s.depth_frames : s.color_frames); });
            return ok;
        };
        if (is_depth) {
            auto depth = decode_z16(bytes, size, w, h, n.stride);
            if (count(depth.ok()))
                queue().push_depth(DepthFrame{.timestamp_us = d.timestamp_us, .arrival_us = d.arrival_us,
                                              .sequence = d.sequence, .depth = std::move(*depth)});
        } else {
            auto rgb = n.fourcc == V4L2_PIX_FMT_YUYV   ? decode_yuyv(bytes, size, w, h, n.stride)
                       : n.fourcc == V4L2_PIX_FMT_NV12 ? decode_nv12(bytes, size, w, h, n.stride)
                                                       : decode_mjpeg(bytes, size, w, h);
            if (count(rgb.ok()))
                queue().push_color(ColorFrame{.timestamp_us = d.timestamp_us, .arrival_us = d.arrival_us,
                                              .sequence = d.sequence, .rgb = std::move(*rgb)});
        }
    }

    // After the device went away: re-open it with the format negotiated at first.
    bool reconnect_device(const std::string& why) {
        m_session.reset();
        return reconnect(why, [&] {
            auto session = std::make_unique<Session>(m_sys, info().spec);
            SessionError err;
            if (!session->open(m_path, m_request, &m_negotiated, err)) return err.reason;
            m_session = std::move(session);
            return std::string();
        });
    }

    void run() override {
        while (!stopping()) {
            Session::Dequeued d;
            SessionError err;
            const int r = m_session->next(100, d, err);
            if (r == 0) continue;
            if (r < 0) {
                if (!reconnect_device(err.reason)) return;
                continue;
            }
            deliver(d);
            if (!m_session->queue(d.index, err) && !reconnect_device(err.reason)) return;
        }
    }

    void after_stop() override { m_session.reset(); }

    V4l2Syscalls& m_sys;
    std::string m_path;
    Request m_request;
    std::unique_ptr<Session> m_session;
    Negotiated m_negotiated;
};

}  // namespace

Result<std::unique_ptr<CaptureSource>> open_v4l2_source(const SourceSpec& spec, V4l2Syscalls& sys,
                                                        const SourceOpenOptions& options) {
    const std::string name = spec.kind + ":" + spec.location;
    if (auto ok = check_known_options(spec, {"format", "width", "height", "fps"}); !ok) return ok.error();
    Request request;
    if (auto it = spec.options.find("format"); it != spec.options.end()) {
        const std::string f = it->second;
        request.fourcc = f == "yuyv" ? V4L2_PIX_FMT_YUYV : f == "mjpeg" ? V4L2_PIX_FMT_MJPEG : f == "nv12" ? V4L2_PIX_FMT_NV12
                         : f == "z16" ? V4L2_PIX_FMT_Z16 : 0;
        if (!request.fourcc) return make_error(name + ": unsupported pixel format '" + f + "' (yuyv, mjpeg, nv12, z16)");
    }
    auto width = int_option(spec, "width", 640, 16, 16384);
    auto height = int_option(spec, "height", 480, 16, 16384);
    auto fps = int_option(spec, "fps", 30, 1, 1000);
    for (auto* r : {&width, &height, &fps})
        if (!*r) return r->error();
    request.width = uint32_t(*width), request.height = uint32_t(*height), request.fps = uint32_t(*fps);

    auto session = std::make_unique<Session>(sys, name);
    SessionError err;
    if (!session->open(spec.location, request, nullptr, err)) return make_error(name + ": " + err.reason);
    const Negotiated& n = session->negotiated();
    SourceInfo info;
    info.spec = name;
    info.sensor = session->card() + " (V4L2)";
    const bool depth = n.fourcc == V4L2_PIX_FMT_Z16;
    (depth ? info.has_depth : info.has_color) = true;
    (depth ? info.depth_width : info.color_width) = int(n.width);
    (depth ? info.depth_height : info.color_height) = int(n.height);
    info.depth_unit_m = 0.001;  // UVC Z16 cameras (RealSense) default to 1 mm units
    info.nominal_fps = n.fps();
    info.pair_gap_us = int64_t(5e5 / std::max(1.0, info.nominal_fps));
    char rate[64];
    std::snprintf(rate, sizeof(rate), "%.3g", n.fps());
    info.notes = "V4L2 " + fourcc_name(n.fourcc) + " " + std::to_string(n.width) + "x" + std::to_string(n.height) + " at " +
                 rate + " fps, mmap streaming; intrinsics unknown" + (depth ? "; Z16 read as 1 mm units" : "");
    return std::unique_ptr<CaptureSource>(
        std::make_unique<V4l2Source>(sys, spec.location, request, options, std::move(info), std::move(session)));
}

std::vector<V4l2DeviceInfo> enumerate_v4l2(V4l2Syscalls& sys) {
    std::vector<V4l2DeviceInfo> out;
    for (const std::string& path : sys.list_devices()) {
        V4l2DeviceInfo info;
        info.path = path;
        const int fd = sys.open(path.c_str(), O_RDWR | O_NONBLOCK);
        if (fd < 0) {
            info.error = "cannot open: " + errno_text(errno);
            out.push_back(std::move(info));
            continue;
        }
        v4l2_capability cap{};
        if (xioctl(sys, fd, VIDIOC_QUERYCAP, &cap) < 0) {
            info.error = "VIDIOC_QUERYCAP: " + errno_text(errno);
        } else {
            info.card = reinterpret_cast<const char*>(cap.card);
            info.driver = reinterpret_cast<const char*>(cap.driver);
            info.bus_info = reinterpret_cast<const char*>(cap.bus_info);
            const uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
            info.capture = (caps & V4L2_CAP_VIDEO_CAPTURE) && (caps & V4L2_CAP_STREAMING);
            for (v4l2_fmtdesc d{.index = 0, .type = V4L2_BUF_TYPE_VIDEO_CAPTURE}; info.capture && xioctl(sys, fd, VIDIOC_ENUM_FMT, &d) == 0; ++d.index) {
                V4l2FormatInfo f{.pixelformat = d.pixelformat, .description = reinterpret_cast<const char*>(d.description),
                                 .supported = decodable(d.pixelformat)};
                for (v4l2_frmsizeenum s{.index = 0, .pixel_format = d.pixelformat}; xioctl(sys, fd, VIDIOC_ENUM_FRAMESIZES, &s) == 0; ++s.index) {
                    if (s.type != V4L2_FRMSIZE_TYPE_DISCRETE) {
                        f.modes.push_back("stepwise " + std::to_string(s.stepwise.min_width) + "x" + std::to_string(s.stepwise.min_height) +
                                          "–" + std::to_string(s.stepwise.max_width) + "x" + std::to_string(s.stepwise.max_height));
                        break;
                    }
                    std::string mode = std::to_string(s.discrete.width) + "x" + std::to_string(s.discrete.height) + "@";
                    bool first = true;
                    for (v4l2_frmivalenum iv{.index = 0, .pixel_format = d.pixelformat, .width = s.discrete.width, .height = s.discrete.height};
                         xioctl(sys, fd, VIDIOC_ENUM_FRAMEINTERVALS, &iv) == 0 && iv.type == V4L2_FRMIVAL_TYPE_DISCRETE && iv.discrete.numerator; ++iv.index) {
                        char r[32];
                        std::snprintf(r, sizeof(r), "%s%.3g", first ? "" : ",", double(iv.discrete.denominator) / iv.discrete.numerator);
                        mode += r;
                        first = false;
                    }
                    f.modes.push_back(mode);
                }
                info.formats.push_back(std::move(f));
            }
        }
        sys.close(fd);
        out.push_back(std::move(info));
    }
    return out;
}

}  // namespace headon::capture
