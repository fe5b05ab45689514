#include "engine/capture/kinect_depth.h"

#include <cmath>

namespace headon::capture {
namespace {

constexpr double kA = 123.6, kB = 2842.5, kC = 1.1863;  // mm, raw units, radians

double raw_to_mm_exact(double raw) { return kA * std::tan(raw / kB + kC); }
double mm_to_raw_exact(double mm) { return (std::atan(mm / kA) - kC) * kB; }

}  // namespace

uint16_t kinect_raw_to_mm(uint16_t raw) {
    if (raw >= kKinectRawInvalid) return 0;
    const double mm = raw_to_mm_exact(raw);
    // Past the pole of tan (raw ≳ 1093) the model has no meaning.
    if (!(raw / kB + kC < M_PI / 2) || mm < kKinectMinMm || mm > kKinectMaxMm) return 0;
    return uint16_t(std::lround(mm));
}

uint16_t kinect_mm_to_raw(uint16_t mm) {
    if (mm < kKinectMinMm || mm > kKinectMaxMm) return kKinectRawInvalid;
    const long raw = std::lround(mm_to_raw_exact(mm));
    // At the range ends the nearest raw value may decode outside the range: then there is no
    // reading, as the sensor would give none.
    if (raw < 0 || raw >= kKinectRawInvalid || kinect_raw_to_mm(uint16_t(raw)) == 0) return kKinectRawInvalid;
    return uint16_t(raw);
}

double kinect_quantisation_mm(uint16_t mm) {
    const double raw = mm_to_raw_exact(mm);
    return raw_to_mm_exact(raw + 0.5) - double(mm);
}

}  // namespace headon::capture
