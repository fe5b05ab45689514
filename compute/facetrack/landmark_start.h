#pragma once
// The RGB-only mode's start and restart (issue 11): the rigid pose that maps the current identity's
// landmark vertices onto the detected 2-D landmarks, by PnP (OpenCV's EPnP, refined by its
// Levenberg–Marquardt on the reprojection error). Once per start, on the CPU: not per-frame work.
// The jaw contour (iBUG 0–16) is left out — its points follow the silhouette, not fixed vertices.
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "compute/landmarks/face_landmarks.h"
#include "engine/util/camera.h"

namespace headon::facetrack {

struct LandmarkStart {
    glm::dmat4 model_to_camera{1.0};
    double rms_px = 0;   // reprojection error of the landmarks used
    size_t used = 0;
};

// `vertices`: the 68 landmark vertices in model space (metres). nullopt: fewer than 6 finite
// non-jaw landmarks, PnP failed, or it put the face behind the camera.
std::optional<LandmarkStart> landmark_pnp_start(const std::vector<glm::dvec3>& vertices,
                                                const landmarks::LandmarkPoints& points, const Intrinsics& camera);

}  // namespace headon::facetrack
