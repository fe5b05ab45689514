#pragma once
// The frontal frame of a body-calibration recording (issue 9 item 2): among candidate frames, the
// one whose detected landmarks look most symmetric (landmark_yaw_score closest to 0). `headon
// fit-face` and `headon calibrate` both search with this.
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "compute/landmarks/landmark_detector.h"
#include "engine/io/sequence.h"

namespace headon::facefit {

struct FrontalFrame {
    size_t frame = 0;  // sequence frame index
    landmarks::LandmarkPoints points{};
    double yaw_score = 0;
};

// (candidates done, candidates in all, frame, faces found in it).
using FrontalProgress = std::function<void(size_t done, size_t total, size_t frame, size_t faces)>;

// Errors: a frame that cannot be read (named). No face in any candidate: nullopt.
Result<std::optional<FrontalFrame>> find_frontal_frame(const io::Sequence& sequence, const std::vector<size_t>& candidates,
                                                       landmarks::LandmarkDetector& detector,
                                                       const FrontalProgress& progress = {});

}  // namespace headon::facefit
