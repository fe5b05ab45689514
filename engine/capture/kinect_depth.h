#pragma once
// Kinect v1 raw depth (FREENECT_DEPTH_11BIT: one uint16 per pixel, an 11-bit disparity-like value,
// 2047 = no reading) ↔ millimetres.
//
// A real Kinect converts with its own factory calibration when libfreenect is asked for
// FREENECT_DEPTH_REGISTERED or FREENECT_DEPTH_MM, which is what the Kinect source asks for when the
// library offers those modes. Debian's fakenect (libfreenect 0.5.3) plays back only 11-bit depth,
// so for that mode — and for the dump tool that writes fakenect recordings — one documented
// uncalibrated model is used in both directions: the OpenKinect community's fit
//     depth_m = 0.1236 · tan(raw / 2842.5 + 1.1863)
// (openkinect.org, "Imaging Information"). Quantisation is that of the sensor: about 1 mm per step
// at 0.5 m, 45 mm at 4 m; kinect_quantisation_mm says how much error that allows at a depth.
#include <cstdint>

namespace headon::capture {

inline constexpr uint16_t kKinectRawInvalid = 2047;
// Depths the model represents (the sensor's useful range is ~0.4–4.5 m); outside → invalid.
inline constexpr uint16_t kKinectMinMm = 320, kKinectMaxMm = 10000;

// 0 for 2047 and for raw values whose depth lies outside [kKinectMinMm, kKinectMaxMm].
uint16_t kinect_raw_to_mm(uint16_t raw);
// The nearest raw value; 2047 for 0, for depths outside [kKinectMinMm, kKinectMaxMm], and where
// the nearest raw value decodes outside that range (within one quantisation step of its ends).
uint16_t kinect_mm_to_raw(uint16_t mm);
// The largest depth error that rounding `mm` to the nearest raw value can cause: half a raw step
// on the far side (the model is convex, so the far half-step is the larger one).
double kinect_quantisation_mm(uint16_t mm);

}  // namespace headon::capture
