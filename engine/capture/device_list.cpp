#include "engine/capture/device_list.h"

#include <libfreenect.h>

#include <cstdio>

#include "engine/capture/openni_source.h"
#include "engine/capture/pixel_decode.h"
#include "engine/capture/usb_discovery.h"
#include "engine/capture/v4l2_source.h"

namespace headon::capture {

Result<int> count_kinects() {
    freenect_context* ctx = nullptr;
    if (freenect_init(&ctx, nullptr) < 0) return make_error("libfreenect cannot start (libusb initialisation failed)");
    freenect_set_log_level(ctx, FREENECT_LOG_FATAL);
    const int n = freenect_num_devices(ctx);
    freenect_shutdown(ctx);
    return n < 0 ? 0 : n;
}

CaptureDeviceList list_capture_devices(V4l2Syscalls& v4l2) {
    CaptureDeviceList out;
    const auto nodes = enumerate_v4l2(v4l2);
    out.notes.push_back("V4L2: " + std::to_string(nodes.size()) + " /dev/video* node(s)");
    for (const V4l2DeviceInfo& d : nodes) {
        CaptureDeviceEntry e;
        e.name = d.card.empty() ? d.path : d.card + " (" + d.driver + ", " + d.bus_info + ")";
        if (!d.error.empty()) {
            e.details = d.path + ": " + d.error;
        } else if (!d.capture) {
            e.details = d.path + ": not a capture node (metadata or output)";
        } else {
            bool any = false;
            for (const V4l2FormatInfo& f : d.formats) {
                e.details += (e.details.empty() ? "" : "; ") + fourcc_name(f.pixelformat) + (f.supported ? "" : " (not decoded)");
                for (const std::string& m : f.modes) e.details += " " + m;
                any = any || f.supported;
            }
            if (any) e.source = "v4l2:" + d.path;
            else e.details += "; no pixel format HeadOn decodes";
        }
        out.devices.push_back(std::move(e));
    }
    if (auto kinects = count_kinects()) {
        out.notes.push_back("libfreenect: " + std::to_string(*kinects) + " Kinect v1");
        for (int i = 0; i < *kinects; ++i) out.devices.push_back({"kinect:" + std::to_string(i), "Microsoft Kinect v1", "libfreenect"});
    } else {
        out.notes.push_back("libfreenect: " + kinects.error().reason);
    }
    if (auto openni = enumerate_openni()) {
        out.notes.push_back("OpenNI2: " + std::to_string(openni->size()) + " device(s)");
        for (size_t i = 0; i < openni->size(); ++i) {
            const OpenniDeviceInfo& d = (*openni)[i];
            char ids[32];
            std::snprintf(ids, sizeof(ids), "%04x:%04x", d.usb_vendor, d.usb_product);
            out.devices.push_back({"openni:" + std::to_string(i), d.vendor + " " + d.name, d.uri + " (" + ids + ")"});
        }
    } else {
        out.notes.push_back("OpenNI2: " + openni.error().reason);
    }
    if (auto usb = list_usb_sensors()) {
        out.notes.push_back("USB: " + std::to_string(usb->size()) + " known RGB-D sensor id(s) on the bus");
        for (const UsbSensor& s : *usb) {
            char ids[64];
            std::snprintf(ids, sizeof(ids), "USB %04x:%04x at bus %u address %u", s.vendor, s.product, s.bus, s.address);
            out.devices.push_back({"", s.sensor.name, std::string(ids) + (s.sensor.handler.empty() ? "" : "; opened as " + s.sensor.handler)});
        }
    } else {
        out.notes.push_back("USB: " + usb.error().reason);
    }
    return out;
}

}  // namespace headon::capture
