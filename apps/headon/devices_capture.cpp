// The cameras-and-sensors part of `headon devices`: every capture device and the source that opens it.
#include <cstdio>

#include "apps/headon/commands.h"
#include "engine/capture/device_list.h"

namespace headon::cli {

void print_capture_devices() {
    const capture::CaptureDeviceList list = capture::list_capture_devices();
    std::printf("cameras and sensors:\n");
    if (list.devices.empty()) std::printf("  none found\n");
    for (const auto& d : list.devices)
        std::printf("  %-22s %s\n  %-22s %s\n", d.source.empty() ? "(no source)" : d.source.c_str(), d.name.c_str(), "",
                    d.details.c_str());
    for (const auto& note : list.notes) std::printf("  searched %s\n", note.c_str());
    std::printf("  (file:DIR plays a sequence folder or video; see docs/capture.md)\n\nVulkan devices:\n");
}

}  // namespace headon::cli
