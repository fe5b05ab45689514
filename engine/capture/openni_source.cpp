#include "engine/capture/openni_source.h"

#include <OpenNI.h>

#include <cstring>
#include <mutex>

#include "engine/capture/frame_queue.h"
#include "engine/capture/threaded_source.h"

namespace headon::capture {
namespace {

// OpenNI2 keeps a process-wide driver list; initialise once and keep it (shutdown at exit would
// race with sources still streaming).
Result<void> initialise_openni() {
    static std::mutex mutex;
    static bool done = false;
    static std::string failure;
    std::lock_guard lock(mutex);
    if (!done) {
        if (openni::OpenNI::initialize() != openni::STATUS_OK)
            failure = std::string("OpenNI2 cannot initialise: ") + openni::OpenNI::getExtendedError();
        done = true;
    }
    if (!failure.empty()) return make_error(failure);
    return {};
}

bool pick_mode(openni::VideoStream& stream, openni::PixelFormat format) {
    const openni::Array<openni::VideoMode>& modes = stream.getSensorInfo().getSupportedVideoModes();
    for (int i = 0; i < modes.getSize(); ++i) {
        if (modes[i].getPixelFormat() == format && modes[i].getResolutionX() == 640 && modes[i].getResolutionY() == 480 &&
            modes[i].getFps() == 30)
            return stream.setVideoMode(modes[i]) == openni::STATUS_OK;
    }
    return false;
}

class OpenniSource final : public ThreadedSource {
public:
    explicit OpenniSource(SourceInfo info) : ThreadedSource(std::move(info)) {}
    ~OpenniSource() override {
        stop();
        m_color.destroy();
        m_depth.destroy();
        m_device.close();
    }

    Result<void> open(const char* uri) {
        if (m_device.open(uri) != openni::STATUS_OK)
            return make_error(info().spec + ": cannot open the device: " + openni::OpenNI::getExtendedError());
        if (m_color.create(m_device, openni::SENSOR_COLOR) != openni::STATUS_OK || !pick_mode(m_color, openni::PIXEL_FORMAT_RGB888))
            return make_error(info().spec + ": no 640x480 RGB888 colour stream at 30 Hz");
        if (m_depth.create(m_device, openni::SENSOR_DEPTH) != openni::STATUS_OK || !pick_mode(m_depth, openni::PIXEL_FORMAT_DEPTH_1_MM))
            return make_error(info().spec + ": no 640x480 1 mm depth stream at 30 Hz");
        if (m_device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR)) {
            m_registered = m_device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) == openni::STATUS_OK;
        }
        m_device.setDepthColorSyncEnabled(true);
        SourceInfo& described = mutable_info();
        described.depth_registered_to_color = m_registered;
        if (m_registered) described.depth_to_color = glm::dmat4(1.0);
        described.notes = std::string("OpenNI2 RGB888 + DEPTH_1_MM 640x480@30") +
                          (m_registered ? ", depth registered to colour by the driver" : ", depth not registered") +
                          "; intrinsics unknown";
        return {};
    }

private:
    Result<void> before_start() override {
        if (m_color.start() != openni::STATUS_OK || m_depth.start() != openni::STATUS_OK)
            return make_error(info().spec + ": cannot start the streams: " + openni::OpenNI::getExtendedError());
        return {};
    }

    void after_stop() override {
        m_color.stop();
        m_depth.stop();
    }

    void run() override {
        openni::VideoStream* streams[] = {&m_color, &m_depth};
        openni::VideoFrameRef frame;
        while (!stopping()) {
            int ready = -1;
            const openni::Status s = openni::OpenNI::waitForAnyStream(streams, 2, &ready, 200);
            if (s == openni::STATUS_TIME_OUT) continue;
            if (s != openni::STATUS_OK || streams[ready]->readFrame(&frame) != openni::STATUS_OK) {
                return finish(SourceState::failed,
                              info().spec + ": device disconnected (" + openni::OpenNI::getExtendedError() + ")");
            }
            const int64_t now = steady_now_us();
            const int w = frame.getWidth(), h = frame.getHeight();
            update_status([&](SourceStatus& s) { ++(ready == 0 ? s.color_frames : s.depth_frames); });  // before the push
            if (ready == 0) {
                ColorFrame c{.timestamp_us = int64_t(frame.getTimestamp()), .arrival_us = now, .sequence = uint64_t(frame.getFrameIndex()),
                             .rgb = Image<glm::u8vec3>(w, h)};
                for (int y = 0; y < h; ++y)
                    std::memcpy(&c.rgb.at(0, y), static_cast<const uint8_t*>(frame.getData()) + size_t(y) * size_t(frame.getStrideInBytes()), size_t(w) * 3);
                queue().push_color(std::move(c));
            } else {
                DepthFrame d{.timestamp_us = int64_t(frame.getTimestamp()), .arrival_us = now, .sequence = uint64_t(frame.getFrameIndex()),
                             .depth = Image<uint16_t>(w, h)};
                for (int y = 0; y < h; ++y)
                    std::memcpy(&d.depth.at(0, y), static_cast<const uint8_t*>(frame.getData()) + size_t(y) * size_t(frame.getStrideInBytes()), size_t(w) * 2);
                queue().push_depth(std::move(d));
            }
        }
    }

    openni::Device m_device;
    openni::VideoStream m_color, m_depth;
    bool m_registered = false;
};

}  // namespace

Result<std::vector<OpenniDeviceInfo>> enumerate_openni() {
    if (auto ok = initialise_openni(); !ok) return ok.error();
    openni::Array<openni::DeviceInfo> list;
    openni::OpenNI::enumerateDevices(&list);
    std::vector<OpenniDeviceInfo> out;
    for (int i = 0; i < list.getSize(); ++i)
        out.push_back({list[i].getUri(), list[i].getVendor(), list[i].getName(), list[i].getUsbVendorId(), list[i].getUsbProductId()});
    return out;
}

Result<std::unique_ptr<CaptureSource>> open_openni_source(const SourceSpec& spec, const SourceOpenOptions&) {
    const std::string name = spec.kind + ":" + spec.location;
    if (auto ok = check_known_options(spec, {}); !ok) return ok.error();
    char* end = nullptr;
    const long index = std::strtol(spec.location.c_str(), &end, 10);
    if (!end || *end || index < 0 || index > 63) return make_error(name + ": the device index must be a number 0–63");
    auto devices = enumerate_openni();
    if (!devices) return make_error(name + ": " + devices.error().reason);
    if (size_t(index) >= devices->size())
        return make_error(name + ": no OpenNI2 device " + std::to_string(index) + " (OpenNI2 enumerates " +
                          std::to_string(devices->size()) + " device(s); drivers in /usr/lib/x86_64-linux-gnu/OpenNI2/Drivers: "
                          "PS1080 for Asus Xtion / PrimeSense; Orbbec needs Orbbec's own driver)");
    const OpenniDeviceInfo& d = (*devices)[size_t(index)];
    SourceInfo info;
    info.spec = name;
    info.sensor = d.vendor + " " + d.name + " (OpenNI2)";
    info.has_color = info.has_depth = true;
    info.color_width = info.depth_width = 640;
    info.color_height = info.depth_height = 480;
    info.depth_unit_m = 0.001;
    info.nominal_fps = 30;
    info.pair_gap_us = 16'667;
    auto source = std::make_unique<OpenniSource>(std::move(info));
    if (auto ok = source->open(d.uri.c_str()); !ok) return ok.error();
    return std::unique_ptr<CaptureSource>(std::move(source));
}

}  // namespace headon::capture
