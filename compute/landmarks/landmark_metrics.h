#pragma once
// Landmark error, as the 300-W benchmark defines it: the mean point-to-point distance over the
// points compared, divided by the ground truth's outer-eye-corner distance (points 36 and 45) —
// the "inter-ocular" NME. A fraction (0.031 = 3.1 %).
#include <vector>

#include "compute/landmarks/face_landmarks.h"
#include "engine/util/result.h"

namespace headon::landmarks {

struct NmeOptions {
    int first = 0, last = kLandmarkCount - 1;  // the points compared, inclusive (17…67: the 51 inner points)
    // Optional per-point mask (68 entries); a point whose entry is false is left out.
    std::vector<bool> use;
};

// Errors: an empty range, no point left by the mask, a mask of the wrong length, a degenerate
// normaliser (the truth's outer eye corners closer than 1 pixel).
Result<double> nme(const LandmarkPoints& predicted, const LandmarkPoints& truth, const NmeOptions& options = {});

// The mean point-to-point distance in pixels, without the normaliser (the same errors otherwise):
// what a turned face is measured by, whose projected eye-corner distance tends to 0 at 90° yaw.
Result<double> mean_distance_px(const LandmarkPoints& predicted, const LandmarkPoints& truth,
                                const NmeOptions& options = {});

inline NmeOptions inner_points() { return {.first = kFirstInnerLandmark, .last = kLandmarkCount - 1}; }

}  // namespace headon::landmarks
