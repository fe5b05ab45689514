#include "compute/facetrack/landmark_start.h"

#include <cmath>

#include <opencv2/calib3d.hpp>

namespace headon::facetrack {

namespace {
constexpr size_t k_first_fixed = 17;  // iBUG 0–16: the jaw contour
}

std::optional<LandmarkStart> landmark_pnp_start(const std::vector<glm::dvec3>& vertices,
                                                const landmarks::LandmarkPoints& points, const Intrinsics& camera) {
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (size_t l = k_first_fixed; l < points.size() && l < vertices.size(); ++l) {
        if (!std::isfinite(points[l].x) || !std::isfinite(points[l].y)) continue;
        object.emplace_back(vertices[l].x, vertices[l].y, vertices[l].z);
        image.emplace_back(points[l].x, points[l].y);
    }
    if (object.size() < 6) return std::nullopt;
    // Our pixel convention (centres at +0.5, u = fx·x/z + cx) is the formula OpenCV projects with.
    const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
    cv::Mat rvec, tvec;
    if (!cv::solvePnP(object, image, k, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_EPNP)) return std::nullopt;
    if (!cv::solvePnP(object, image, k, cv::noArray(), rvec, tvec, true, cv::SOLVEPNP_ITERATIVE)) return std::nullopt;
    cv::Matx33d r;
    cv::Rodrigues(rvec, r);
    LandmarkStart out;
    for (int c = 0; c < 3; ++c) {
        for (int row = 0; row < 3; ++row) out.model_to_camera[c][row] = r(row, c);
        out.model_to_camera[3][c] = tvec.at<double>(c);
    }
    double sum = 0;
    for (size_t i = 0; i < object.size(); ++i) {
        const glm::dvec3 p(out.model_to_camera * glm::dvec4(object[i].x, object[i].y, object[i].z, 1.0));
        if (!(p.z > 0)) return std::nullopt;  // the mirrored solution: the face behind the camera
        const double du = camera.fx * p.x / p.z + camera.cx - image[i].x, dv = camera.fy * p.y / p.z + camera.cy - image[i].y;
        sum += du * du + dv * dv;
    }
    out.rms_px = std::sqrt(sum / double(object.size()));
    out.used = object.size();
    if (!std::isfinite(out.rms_px)) return std::nullopt;
    return out;
}

}  // namespace headon::facetrack
