#include "engine/capture/kinect_source.h"

#include <libfreenect.h>

#include <array>
#include <cstring>

#include "engine/capture/frame_queue.h"
#include "engine/capture/kinect_depth.h"
#include "engine/capture/threaded_source.h"

namespace headon::capture {
namespace {

constexpr int kWidth = 640, kHeight = 480;

Intrinsics nominal(double f) { return Intrinsics{.fx = f, .fy = f, .cx = kWidth / 2.0, .cy = kHeight / 2.0, .width = kWidth, .height = kHeight}; }

// One libfreenect context with one open device, configured and streaming.
class Connection {
public:
    ~Connection() { close(); }

    bool open(int index, bool& registered, std::string& error, void* user, freenect_depth_cb depth_cb, freenect_video_cb video_cb) {
        if (freenect_init(&m_ctx, nullptr) < 0) {
            m_ctx = nullptr;
            error = "libfreenect cannot start (libusb initialisation failed)";
            return false;
        }
        freenect_set_log_level(m_ctx, FREENECT_LOG_ERROR);
        freenect_select_subdevices(m_ctx, FREENECT_DEVICE_CAMERA);
        const int count = freenect_num_devices(m_ctx);
        if (index >= count) {
            error = "no Kinect v1 number " + std::to_string(index) + " (libfreenect finds " + std::to_string(count < 0 ? 0 : count) + ")";
            return false;
        }
        if (freenect_open_device(m_ctx, &m_dev, index) < 0) {
            m_dev = nullptr;
            error = "cannot open Kinect " + std::to_string(index) + " (in use, or no permission: install libfreenect's udev rules)";
            return false;
        }
        // Registered depth if the library has it; else raw 11-bit (all fakenect 0.5.3 plays back).
        freenect_frame_mode depth_mode{};
        registered = false;
        for (int i = 0; i < freenect_get_depth_mode_count(); ++i) {
            const freenect_frame_mode m = freenect_get_depth_mode(i);
            if (!m.is_valid || m.resolution != FREENECT_RESOLUTION_MEDIUM) continue;
            if (m.depth_format == FREENECT_DEPTH_REGISTERED) depth_mode = m, registered = true;
            if (m.depth_format == FREENECT_DEPTH_11BIT && !registered) depth_mode = m;
        }
        freenect_frame_mode video_mode{};
        for (int i = 0; i < freenect_get_video_mode_count(); ++i) {
            const freenect_frame_mode m = freenect_get_video_mode(i);
            if (m.is_valid && m.resolution == FREENECT_RESOLUTION_MEDIUM && m.video_format == FREENECT_VIDEO_RGB) video_mode = m;
        }
        if (!depth_mode.is_valid || !video_mode.is_valid || depth_mode.width != kWidth || video_mode.width != kWidth) {
            error = "libfreenect offers no 640x480 RGB video mode with registered or 11-bit depth";
            return false;
        }
        freenect_set_user(m_dev, user);
        freenect_set_depth_callback(m_dev, depth_cb);
        freenect_set_video_callback(m_dev, video_cb);
        if (freenect_set_depth_mode(m_dev, depth_mode) < 0 || freenect_set_video_mode(m_dev, video_mode) < 0) {
            error = "libfreenect refused the depth or video mode";
            return false;
        }
        if (freenect_start_depth(m_dev) < 0 || freenect_start_video(m_dev) < 0) {
            error = "cannot start the Kinect's streams";
            return false;
        }
        m_started = true;
        return true;
    }

    void set_user(void* user) { freenect_set_user(m_dev, user); }

    // < 0: the device (or the recording) is gone.
    int process() {
        timeval timeout{.tv_sec = 0, .tv_usec = 100'000};
        return freenect_process_events_timeout(m_ctx, &timeout);
    }

    void close() {
        if (m_dev) {
            if (m_started) {
                freenect_stop_depth(m_dev);
                freenect_stop_video(m_dev);
            }
            freenect_close_device(m_dev);
            m_dev = nullptr;
        }
        if (m_ctx) freenect_shutdown(m_ctx);
        m_ctx = nullptr;
        m_started = false;
    }

private:
    freenect_context* m_ctx = nullptr;
    freenect_device* m_dev = nullptr;
    bool m_started = false;
};

class KinectSource final : public ThreadedSource {
public:
    KinectSource(int index, SourceOpenOptions options, SourceInfo info, bool registered, std::unique_ptr<Connection> connection)
        : ThreadedSource(std::move(info), options), m_index(index), m_registered(registered), m_connection(std::move(connection)) {
        m_connection->set_user(this);
    }
    ~KinectSource() override { stop(); }

    static void on_depth(freenect_device* dev, void* data, uint32_t timestamp) {
        static_cast<KinectSource*>(freenect_get_user(dev))->depth(static_cast<const uint16_t*>(data), timestamp);
    }
    static void on_video(freenect_device* dev, void* data, uint32_t timestamp) {
        static_cast<KinectSource*>(freenect_get_user(dev))->video(static_cast<const uint8_t*>(data), timestamp);
    }

private:
    // libfreenect calls these from inside process(), i.e. on the capture thread.
    void depth(const uint16_t* data, uint32_t timestamp) {
        const int64_t now = steady_now_us();
        DepthFrame f{.timestamp_us = now, .arrival_us = now, .sequence = m_depth_seq++, .device_timestamp = timestamp,
                     .depth = Image<uint16_t>(kWidth, kHeight)};
        if (m_registered) std::memcpy(f.depth.pixels.data(), data, f.depth.size_bytes());
        else for (size_t i = 0; i < f.depth.pixels.size(); ++i) f.depth.pixels[i] = m_raw_to_mm[data[i] & 2047];
        frame_delivered();
        update_status([](SourceStatus& s) { ++s.depth_frames; });  // before the push: see deliver in v4l2_source
        queue().push_depth(std::move(f));
    }
    void video(const uint8_t* data, uint32_t timestamp) {
        const int64_t now = steady_now_us();
        ColorFrame f{.timestamp_us = now, .arrival_us = now, .sequence = m_color_seq++, .device_timestamp = timestamp,
                     .rgb = Image<glm::u8vec3>(kWidth, kHeight)};
        std::memcpy(f.rgb.pixels.data(), data, f.rgb.size_bytes());
        frame_delivered();
        update_status([](SourceStatus& s) { ++s.color_frames; });
        queue().push_color(std::move(f));
    }

    void run() override {
        while (!stopping()) {
            if (m_connection->process() >= 0) continue;
            // The end of a fakenect recording looks the same; a re-opened recording plays again,
            // so only a delivered frame (frame_delivered) gives the attempts back.
            const bool reopened = reconnect(
                "libfreenect_process_events failed (USB device gone, or the end of a fakenect recording)", [&] {
                    m_connection.reset();
                    auto connection = std::make_unique<Connection>();
                    bool registered = false;
                    std::string error;
                    if (!connection->open(m_index, registered, error, this, on_depth, on_video)) return error;
                    if (registered != m_registered) return std::string("the re-opened device offers another depth mode");
                    m_connection = std::move(connection);
                    return std::string();
                });
            if (!reopened) return;
        }
    }

    void after_stop() override { m_connection.reset(); }

    int m_index;
    bool m_registered;
    std::unique_ptr<Connection> m_connection;
    uint64_t m_color_seq = 0, m_depth_seq = 0;
    // kinect_raw_to_mm for every 11-bit value: a tan per pixel would delay the colour callback
    // that follows behind the depth one by milliseconds and spoil the pairing by arrival time.
    std::array<uint16_t, 2048> m_raw_to_mm = [] {
        std::array<uint16_t, 2048> t{};
        for (size_t r = 0; r < t.size(); ++r) t[r] = kinect_raw_to_mm(uint16_t(r));
        return t;
    }();
};

}  // namespace

Result<std::unique_ptr<CaptureSource>> open_kinect_source(const SourceSpec& spec, const SourceOpenOptions& options) {
    const std::string name = spec.kind + ":" + spec.location;
    if (auto ok = check_known_options(spec, {}); !ok) return ok.error();
    char* end = nullptr;
    const long index = std::strtol(spec.location.c_str(), &end, 10);
    if (!end || *end || index < 0 || index > 63) return make_error(name + ": the device index must be a number 0–63");
    // Callbacks run only inside process_events (the source's thread), by which time the source
    // has set itself as libfreenect's user pointer.
    auto connection = std::make_unique<Connection>();
    bool registered = false;
    std::string error;
    if (!connection->open(int(index), registered, error, nullptr, KinectSource::on_depth, KinectSource::on_video))
        return make_error(name + ": " + error);
    SourceInfo info;
    info.spec = name;
    info.sensor = "Microsoft Kinect v1 (libfreenect)";
    info.has_color = info.has_depth = true;
    info.color_width = info.depth_width = kWidth;
    info.color_height = info.depth_height = kHeight;
    info.depth_unit_m = 0.001;
    info.nominal_fps = 30;
    info.pair_gap_us = 16'667;
    info.color_intrinsics = nominal(525.0);
    info.depth_intrinsics = registered ? nominal(525.0) : nominal(585.0);
    info.depth_registered_to_color = registered;
    if (registered) info.depth_to_color = glm::dmat4(1.0);
    info.notes = registered ? "FREENECT_VIDEO_RGB + FREENECT_DEPTH_REGISTERED (mm, in the colour camera); nominal intrinsics"
                            : "FREENECT_VIDEO_RGB + FREENECT_DEPTH_11BIT (the library offers no registered mode, e.g. fakenect): "
                              "depth converted to mm by the uncalibrated model of kinect_depth.h and left in the depth camera; "
                              "nominal intrinsics";
    auto source = std::make_unique<KinectSource>(int(index), options, std::move(info), registered, std::move(connection));
    return std::unique_ptr<CaptureSource>(std::move(source));
}

}  // namespace headon::capture
