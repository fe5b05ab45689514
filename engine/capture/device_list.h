#pragma once
// Every camera and RGB-D sensor HeadOn can see, and the source that handles each — what
// `headon devices` prints. Each backend is asked in turn (V4L2 nodes through the seam, libfreenect,
// OpenNI2, the USB bus through libusb); a backend that cannot answer says why in its note, so an
// empty list is never silent.
#include <string>
#include <vector>

#include "engine/capture/v4l2_syscalls.h"
#include "engine/util/result.h"

namespace headon::capture {

struct CaptureDeviceEntry {
    std::string source;   // the name to open it with: "v4l2:/dev/video0", "kinect:0", "openni:0", or "" (no source)
    std::string name;     // what it is
    std::string details;  // formats and modes, USB ids
};

struct CaptureDeviceList {
    std::vector<CaptureDeviceEntry> devices;
    std::vector<std::string> notes;  // per backend: what was searched and what it said
};

CaptureDeviceList list_capture_devices(V4l2Syscalls& v4l2 = kernel_v4l2_syscalls());

// libfreenect's device count (0 without a Kinect); an error when libfreenect cannot start.
Result<int> count_kinects();

}  // namespace headon::capture
