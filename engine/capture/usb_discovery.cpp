#include "engine/capture/usb_discovery.h"

#include <libusb.h>

#include <atomic>
#include <thread>

namespace headon::capture {

std::optional<KnownSensor> classify_usb(uint16_t vendor, uint16_t product) {
    if (vendor == 0x045e) {
        if (product == 0x02ae) return KnownSensor{"Microsoft Kinect v1 (camera)", "kinect:N"};
        if (product == 0x02b0) return KnownSensor{"Microsoft Kinect v1 (motor)", ""};
        if (product == 0x02ad) return KnownSensor{"Microsoft Kinect v1 (audio)", ""};
        return std::nullopt;
    }
    if (vendor == 0x1d27 && (product == 0x0600 || product == 0x0601))
        return KnownSensor{product == 0x0600 ? "Asus Xtion / PrimeSense Carmine (0600)" : "Asus Xtion PRO Live (0601)", "openni:N"};
    if (vendor == 0x2bc5) return KnownSensor{"Orbbec depth camera", "openni:N (with Orbbec's OpenNI2 driver) or v4l2 (UVC models)"};
    if (vendor == 0x8086) return KnownSensor{"Intel device (RealSense cameras are UVC)", "v4l2:/dev/videoN (Z16 depth, YUYV colour)"};
    return std::nullopt;
}

namespace {

std::optional<UsbSensor> describe(libusb_device* device) {
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(device, &d) != 0) return std::nullopt;
    auto known = classify_usb(d.idVendor, d.idProduct);
    if (!known) return std::nullopt;
    return UsbSensor{.vendor = d.idVendor, .product = d.idProduct, .bus = libusb_get_bus_number(device),
                     .address = libusb_get_device_address(device), .sensor = *known};
}

}  // namespace

Result<std::vector<UsbSensor>> list_usb_sensors() {
    libusb_context* ctx = nullptr;
    if (int r = libusb_init(&ctx); r != 0) return make_error(std::string("libusb cannot initialise: ") + libusb_error_name(r));
    libusb_device** list = nullptr;
    const ssize_t n = libusb_get_device_list(ctx, &list);
    std::vector<UsbSensor> out;
    if (n < 0) {
        libusb_exit(ctx);
        return make_error(std::string("libusb cannot list devices: ") + libusb_error_name(int(n)));
    }
    for (ssize_t i = 0; i < n; ++i)
        if (auto s = describe(list[i])) out.push_back(*s);
    libusb_free_device_list(list, 1);
    libusb_exit(ctx);
    return out;
}

struct UsbWatcher::State {
    libusb_context* ctx = nullptr;
    libusb_hotplug_callback_handle handle = 0;
    Callback callback;
    std::atomic<bool> stop{false};
    std::thread thread;
};

Result<std::unique_ptr<UsbWatcher>> UsbWatcher::start(Callback on_change) {
    if (!libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG)) return make_error("libusb has no hotplug support on this platform");
    auto watcher = std::unique_ptr<UsbWatcher>(new UsbWatcher());
    watcher->m_state = std::make_unique<State>();
    State& s = *watcher->m_state;
    s.callback = std::move(on_change);
    if (int r = libusb_init(&s.ctx); r != 0) return make_error(std::string("libusb cannot initialise: ") + libusb_error_name(r));
    auto cb = [](libusb_context*, libusb_device* device, libusb_hotplug_event event, void* user) -> int {
        auto* state = static_cast<State*>(user);
        if (auto sensor = describe(device)) state->callback(*sensor, event == LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED);
        return 0;
    };
    const int r = libusb_hotplug_register_callback(
        s.ctx, libusb_hotplug_event(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED | LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT), LIBUSB_HOTPLUG_ENUMERATE,
        LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY, cb, &s, &s.handle);
    if (r != LIBUSB_SUCCESS) {
        libusb_exit(s.ctx);
        s.ctx = nullptr;
        return make_error(std::string("libusb hotplug registration failed: ") + libusb_error_name(r));
    }
    s.thread = std::thread([&s] {
        while (!s.stop) {
            timeval tv{.tv_sec = 0, .tv_usec = 100'000};
            libusb_handle_events_timeout_completed(s.ctx, &tv, nullptr);
        }
    });
    return watcher;
}

UsbWatcher::~UsbWatcher() {
    if (!m_state || !m_state->ctx) return;
    m_state->stop = true;
    if (m_state->thread.joinable()) m_state->thread.join();
    libusb_hotplug_deregister_callback(m_state->ctx, m_state->handle);
    libusb_exit(m_state->ctx);
}

}  // namespace headon::capture
