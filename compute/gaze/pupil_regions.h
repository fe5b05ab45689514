#pragma once
// Where the pupil search looks: each eye's lid polygon from the 68 landmarks and the grid of
// candidate centres over its bounding box — built once on the CPU and used by both the GPU passes
// and the reference, so the two score the same candidates.
//
// Eye order everywhere in compute/gaze is the studio's truth order, the subject's [left, right]:
// eye 0 is iBUG 42–47 (on the image's right for a face toward the camera), eye 1 is iBUG 36–41.
#include <array>

#include "compute/gaze/gaze_params.h"
#include "compute/landmarks/face_landmarks.h"
#include "glsl/common/gaze_interface.h"

namespace headon::gaze {

inline constexpr int kEyes = 2;

// The six iBUG indices of eye e in order around it: outer corner, two upper lid points, inner corner,
// two lower lid points — for eye 0 (42–47, inner corner first in iBUG) re-ordered to the same roles.
struct EyeLandmarks {
    int outer, upper0, upper1, inner, lower0, lower1;  // upper0/lower1 and upper1/lower0 face each other
};
EyeLandmarks eye_landmarks(int eye);

struct PupilRegions {
    std::array<shader::PupilEyeRegion, kEyes> eyes{};
    uint32_t candidates = 0;  // both grids
};

PupilRegions make_pupil_regions(const landmarks::LandmarkPoints& points, const GazeParams& params);

}  // namespace headon::gaze
