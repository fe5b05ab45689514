#pragma once
// openni:N — an OpenNI2 device (Asus Xtion / PrimeSense, the paper's sensor; Orbbec Astra with
// Orbbec's OpenNI2 driver) through Debian's libopenni2: colour (RGB888) and depth (1 mm) at
// 640×480 and 30 Hz, with the driver's depth → colour registration switched on when the device
// supports it (IMAGE_REGISTRATION_DEPTH_TO_COLOR). Frames are read in the source's thread with
// OpenNI::waitForAnyStream; timestamps are the device's (µs), arrival the host clock.
//
// Without a device (this machine, CI) opening reports how many devices OpenNI2 enumerated and
// which drivers it loaded, and fails; streaming has not been run against hardware here.
#include <memory>
#include <string>
#include <vector>

#include "engine/capture/source.h"

namespace headon::capture {

Result<std::unique_ptr<CaptureSource>> open_openni_source(const SourceSpec& spec, const SourceOpenOptions& options);

struct OpenniDeviceInfo {
    std::string uri, vendor, name;
    uint16_t usb_vendor = 0, usb_product = 0;
};

// The devices OpenNI2 enumerates; an error when OpenNI2 cannot initialise.
Result<std::vector<OpenniDeviceInfo>> enumerate_openni();

}  // namespace headon::capture
