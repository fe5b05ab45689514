#include "compute/facefit/landmark_lifting.h"

#include <algorithm>
#include <cmath>

#include "compute/raster/raster_reference.h"

namespace headon::facefit {

double landmark_yaw_score(const landmarks::LandmarkPoints& points) {
    const glm::dvec2 right = points[landmarks::kOuterEyeRight], left = points[landmarks::kOuterEyeLeft];
    const double eyes = glm::length(left - right);
    if (!(eyes > 0)) return INFINITY;
    const glm::dvec2 axis = (left - right) / eyes;
    return glm::dot(points[30] - 0.5 * (left + right), axis) / eyes;
}

LiftedLandmarks lift_landmarks(const landmarks::LandmarkPoints& points, const Intrinsics& intrinsics,
                               const glm::dmat4& proxy_from_camera, const io::TriangleMesh& proxy) {
    LiftedLandmarks out;
    out.points.assign(points.size(), glm::dvec3(0.0));
    out.weights.assign(points.size(), 0.0);
    // The proxy's depth seen from this camera, by the CPU ray cast (exact, once per calibration).
    raster::reference::RaycastImage image = raster::reference::RaycastImage::empty(intrinsics);
    std::vector<glm::dvec3> positions(proxy.positions.begin(), proxy.positions.end());
    raster::reference::raycast_mesh(image, intrinsics, positions, proxy.triangles, glm::inverse(proxy_from_camera), 0.05);
    for (size_t l = landmarks::kFirstInnerLandmark; l < points.size(); ++l) {
        // Bilinear depth over the four pixel centres around the point, all of which must be on the proxy
        // and within 1 cm of each other (no blending across a silhouette).
        const glm::dvec2 p = points[l] - 0.5;
        const int i = int(std::floor(p.x)), j = int(std::floor(p.y));
        if (i < 0 || j < 0 || i + 1 >= intrinsics.width || j + 1 >= intrinsics.height) continue;
        const double fx = p.x - i, fy = p.y - j;
        auto depth = [&](int x, int y) { return image.depth[size_t(y) * size_t(intrinsics.width) + size_t(x)]; };
        const double d00 = depth(i, j), d10 = depth(i + 1, j), d01 = depth(i, j + 1), d11 = depth(i + 1, j + 1);
        const double lo = std::min({d00, d10, d01, d11}), hi = std::max({d00, d10, d01, d11});
        if (!(lo > 0) || hi - lo > 0.01) continue;
        const double z = (1 - fy) * ((1 - fx) * d00 + fx * d10) + fy * ((1 - fx) * d01 + fx * d11);
        const glm::dvec3 camera_point((points[l].x - intrinsics.cx) / intrinsics.fx * z,
                                      (points[l].y - intrinsics.cy) / intrinsics.fy * z, z);
        out.points[l] = glm::dvec3(proxy_from_camera * glm::dvec4(camera_point, 1.0));
        out.weights[l] = 1.0;
        ++out.lifted;
    }
    return out;
}

}  // namespace headon::facefit
