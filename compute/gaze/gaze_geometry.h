#pragma once
// Gaze and lid opening from 2-D landmarks and a pupil (paper §6.1.3), measured in the head's frame
// when its rotation is known.
//
// Model (units of the eye width W, head frame: x toward the subject's left, y down, face toward −z):
// the pupil lies on a sphere of radius ρ = eyeball_radius about a centre c fixed relative to the
// corners' midpoint m, c = pupil_rest − ρ·(0, 0, −1), so that gaze (0, 0) puts it at pupil_rest.
// The eye is small against its distance, so the camera sees it in weak perspective along the ray
// through m: image offset = s · P(R_view · R · (c + ρ·g)), with s (pixels per W) from the corners'
// image distance over the projected length of the head's x axis, P the first two coordinates and
// R_view the rotation taking that ray onto the optical axis. Given the pupil, the two equations fix
// g's projection and g's facing the camera its third component; yaw = atan2(g.x, −g.z), pitch = asin(−g.y)
// (the studio's convention). The paper's linear rule (fraction between the corners × 90° − 45°) is
// this model's small-angle, frontal-head limit with ρ = 0.64 W and the rest pupil at m.
// Without a head rotation R is the identity (a frontal head).
#include <optional>

#include <glm/ext/matrix_double3x3.hpp>
#include <glm/ext/vector_double2.hpp>

#include "compute/gaze/gaze_params.h"
#include "compute/gaze/pupil_regions.h"
#include "engine/util/camera.h"

namespace headon::gaze {

struct EyeCorners {
    glm::dvec2 outer{0}, inner{0};
};
EyeCorners eye_corners(const landmarks::LandmarkPoints& points, int eye);

struct GazeAngles {
    double yaw_deg = 0, pitch_deg = 0;
};

// The rotation that makes the weak-perspective view of an eye at pixel `at` frontal (identity at the
// principal point); with no intrinsics (fx = 0) the identity.
glm::dmat3 view_rotation(const Intrinsics& camera, glm::dvec2 at);

// Eye `eye` (0 the subject's left, 1 the right)'s gaze from its pupil; `rotation` = R_view · R.
GazeAngles eye_gaze(int eye, glm::dvec2 pupil, const EyeCorners& corners, const glm::dmat3& rotation, const GazeParams& params);
// The forward model: where the pupil of a gaze appears (for tests and overlays).
glm::dvec2 pupil_for_gaze(int eye, const GazeAngles& gaze, const EyeCorners& corners, const glm::dmat3& rotation,
                          const GazeParams& params);

// Lid distance over eye width (both lid pairs averaged), each length divided by the projected
// length of the head axis it runs along (y for the lids, x for the corners), so that turning the head
// does not read as opening the eye.
double lid_opening(const landmarks::LandmarkPoints& points, int eye, const glm::dmat3& rotation);

// Unit gaze direction in the head frame and the angle between two gazes (degrees).
glm::dvec3 gaze_direction(const GazeAngles& gaze);
double angle_between_deg(const GazeAngles& a, const GazeAngles& b);

}  // namespace headon::gaze
