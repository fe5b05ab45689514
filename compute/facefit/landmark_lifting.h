#pragma once
// Issue 9 item 2: the 68 landmarks of a frontal calibration frame lifted to 3-D on the proxy. The
// frontal frame is the one whose landmarks look most symmetric (the nose between the eyes); each
// landmark's ray from that frame's camera (its tracked pose and the intrinsics) is cast onto the
// proxy mesh. The jaw contour (0–16) is not lifted: it follows the silhouette, not fixed points.
#include <cstddef>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "compute/landmarks/face_landmarks.h"
#include "engine/io/mesh_file.h"
#include "engine/util/camera.h"

namespace headon::facefit {

// How far the face is turned from the camera, judged from the landmarks alone: the nose tip (30)
// relative to the midpoint of the outer eye corners, in units of their distance (0 = frontal; about
// ±0.5 at 45° of yaw). Used to pick the frontal frame.
double landmark_yaw_score(const landmarks::LandmarkPoints& points);

struct LiftedLandmarks {
    std::vector<glm::dvec3> points;  // 68, proxy space (zero where not lifted)
    std::vector<double> weights;     // 68: 1 lifted, 0 not (jaw contour, no hit on the proxy)
    size_t lifted = 0;
};

// `proxy_from_camera`: the frame's camera in proxy coordinates (the tracked pose of the frame).
LiftedLandmarks lift_landmarks(const landmarks::LandmarkPoints& points, const Intrinsics& intrinsics,
                               const glm::dmat4& proxy_from_camera, const io::TriangleMesh& proxy);

}  // namespace headon::facefit
