#pragma once
// kinect:N — a Microsoft Kinect v1 through libfreenect (which talks USB through libusb).
//
// Colour: FREENECT_VIDEO_RGB at 640×480 (libfreenect demosaics the sensor's Bayer pattern).
// Depth: FREENECT_DEPTH_REGISTERED when the library lists it among its depth modes — millimetres,
// already mapped into the colour camera by libfreenect with the device's factory calibration — so
// colour and depth share the colour intrinsics. Otherwise (Debian's fakenect playback library,
// libfreenect 0.5.3, lists only FREENECT_DEPTH_11BIT) raw 11-bit depth converted to millimetres
// with kinect_depth.h's model, left in the depth camera (not registered; info().notes says so).
// Intrinsics are nominal Kinect v1 values (colour fx = fy = 525, depth fx = fy = 585, principal
// point at the image centre), not a calibration.
//
// Timestamps: the host steady clock when libfreenect's callback ran (the device's own 32-bit
// counter is kept as device_timestamp), so colour and depth pair by arrival. libfreenect's
// process_events runs in the source's thread; an error from it (USB gone, or fakenect's end of
// recording) closes the device, and the source re-opens it up to reconnect_attempts times.
#include <memory>

#include "engine/capture/source.h"

namespace headon::capture {

// Errors: no libfreenect context (libusb cannot start), no device N (naming how many there are),
// the device cannot be opened (permissions: udev rules), no RGB or depth mode, an unknown option.
Result<std::unique_ptr<CaptureSource>> open_kinect_source(const SourceSpec& spec, const SourceOpenOptions& options);

}  // namespace headon::capture
