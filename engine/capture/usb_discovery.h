#pragma once
// RGB-D sensors on the USB bus, found by vendor:product id through libusb, and which HeadOn source
// handles each. Hotplug: UsbWatcher reports arrivals and departures where libusb supports hotplug
// (Linux with usbfs/udev); elsewhere it says so.
//
// Known ids: Kinect v1 camera 045e:02ae (motor 045e:02b0 and audio 045e:02ad are parts of the same
// device), Asus Xtion / PrimeSense 1d27:0600 and 1d27:0601, Orbbec 2bc5:*, Intel RealSense 8086:*
// (Intel's USB vendor id; RealSense cameras are UVC devices with Z16 depth nodes).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/util/result.h"

namespace headon::capture {

struct KnownSensor {
    std::string name;     // "Microsoft Kinect v1 (camera)"
    std::string handler;  // "kinect:N", "openni:N", "v4l2:/dev/videoN (UVC)"; empty for parts no source opens
};

// nullopt for ids that are not an RGB-D sensor this table knows.
std::optional<KnownSensor> classify_usb(uint16_t vendor, uint16_t product);

struct UsbSensor {
    uint16_t vendor = 0, product = 0;
    uint8_t bus = 0, address = 0;
    KnownSensor sensor;
};

// The known sensors attached now. Errors: libusb cannot initialise (no usbfs).
Result<std::vector<UsbSensor>> list_usb_sensors();

// Calls `on_change(sensor, arrived)` from its own thread as known sensors come and go.
class UsbWatcher {
public:
    using Callback = std::function<void(const UsbSensor& sensor, bool arrived)>;
    // Errors: libusb cannot initialise, or has no hotplug support on this platform.
    static Result<std::unique_ptr<UsbWatcher>> start(Callback on_change);
    ~UsbWatcher();

private:
    UsbWatcher() = default;
    struct State;
    std::unique_ptr<State> m_state;
};

}  // namespace headon::capture
