#include "compute/gaze/gaze_geometry.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace headon::gaze {

namespace {

constexpr double kDeg = M_PI / 180.0;

glm::dvec2 project(const glm::dmat3& rotation, const glm::dvec3& v) {
    const glm::dvec3 r = rotation * v;
    return {r.x, r.y};
}

// Pixels per eye width: the corners span W along the head's x axis.
double scale_px(const EyeCorners& corners, const glm::dmat3& rotation) {
    const double axis = std::max(glm::length(project(rotation, {1, 0, 0})), 1e-3);
    return glm::length(corners.outer - corners.inner) / axis;
}

glm::dvec3 eyeball_centre(int eye, const GazeParams& params) {
    const double temple = eye == 0 ? 1.0 : -1.0;  // the subject's left eye sits at +x, its temple further out
    return {temple * params.pupil_rest.x, params.pupil_rest.y, params.pupil_rest.z + params.eyeball_radius};
}

}  // namespace

EyeCorners eye_corners(const landmarks::LandmarkPoints& points, int eye) {
    const EyeLandmarks l = eye_landmarks(eye);
    return {points[l.outer], points[l.inner]};
}

glm::dmat3 view_rotation(const Intrinsics& camera, glm::dvec2 at) {
    if (camera.fx <= 0 || camera.fy <= 0) return glm::dmat3(1.0);
    const glm::dvec3 ray = glm::normalize(glm::dvec3((at.x - camera.cx) / camera.fx, (at.y - camera.cy) / camera.fy, 1.0));
    const glm::dvec3 z(0, 0, 1);
    const glm::dvec3 axis = glm::cross(ray, z);
    const double s = glm::length(axis), c = glm::dot(ray, z);
    if (s < 1e-12) return glm::dmat3(1.0);
    const glm::dvec3 k = axis / s;
    // Rodrigues: the rotation by acos(c) about k, taking `ray` onto +z.
    const glm::dmat3 K(glm::dvec3(0, k.z, -k.y), glm::dvec3(-k.z, 0, k.x), glm::dvec3(k.y, -k.x, 0));
    return glm::dmat3(1.0) + s * K + (1.0 - c) * K * K;
}

GazeAngles eye_gaze(int eye, glm::dvec2 pupil, const EyeCorners& corners, const glm::dmat3& rotation, const GazeParams& params) {
    const double s = scale_px(corners, rotation);
    const glm::dvec2 offset = (pupil - 0.5 * (corners.outer + corners.inner)) / s;
    glm::dvec2 q = (offset - project(rotation, eyeball_centre(eye, params))) / params.eyeball_radius;
    const double len = glm::length(q);
    if (len > 0.999) q *= 0.999 / len;  // beyond the sphere's silhouette: the nearest direction on it
    const glm::dvec3 seen(q.x, q.y, -std::sqrt(1.0 - glm::dot(q, q)));  // facing the camera
    const glm::dvec3 g = glm::transpose(rotation) * seen;
    return {std::atan2(g.x, -g.z) / kDeg, std::asin(std::clamp(-g.y, -1.0, 1.0)) / kDeg};
}

glm::dvec2 pupil_for_gaze(int eye, const GazeAngles& gaze, const EyeCorners& corners, const glm::dmat3& rotation,
                          const GazeParams& params) {
    const glm::dvec3 p = eyeball_centre(eye, params) + params.eyeball_radius * gaze_direction(gaze);
    return 0.5 * (corners.outer + corners.inner) + scale_px(corners, rotation) * project(rotation, p);
}

double lid_opening(const landmarks::LandmarkPoints& points, int eye, const glm::dmat3& rotation) {
    const EyeLandmarks l = eye_landmarks(eye);
    const double lids = 0.5 * (glm::length(points[l.upper0] - points[l.lower1]) + glm::length(points[l.upper1] - points[l.lower0]));
    const double width = glm::length(points[l.outer] - points[l.inner]);
    const double x_axis = std::max(glm::length(project(rotation, {1, 0, 0})), 1e-3);
    const double y_axis = std::max(glm::length(project(rotation, {0, 1, 0})), 1e-3);
    return width > 0 ? (lids / y_axis) / (width / x_axis) : 0.0;
}

glm::dvec3 gaze_direction(const GazeAngles& gaze) {
    const double y = gaze.yaw_deg * kDeg, p = gaze.pitch_deg * kDeg;
    return {std::sin(y) * std::cos(p), -std::sin(p), -std::cos(y) * std::cos(p)};
}

double angle_between_deg(const GazeAngles& a, const GazeAngles& b) {
    return std::acos(std::clamp(glm::dot(gaze_direction(a), gaze_direction(b)), -1.0, 1.0)) / kDeg;
}

}  // namespace headon::gaze
