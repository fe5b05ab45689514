#include "compute/body/skeleton_picture.h"

#include <vector>

#include <opencv2/imgproc.hpp>

#include "compute/raster/raster_reference.h"

namespace headon::body {

Image<glm::u8vec3> skeleton_picture(const Image<glm::u8vec3>& frame, const io::TriangleMesh& proxy,
                                    const io::SkinWeights& weights, const io::Skeleton& skeleton,
                                    const std::optional<io::Skeleton>& truth, const Intrinsics& intrinsics,
                                    const glm::dmat4& camera_from_proxy) {
    const std::vector<glm::dvec3> positions(proxy.positions.begin(), proxy.positions.end());
    raster::reference::RaycastImage image = raster::reference::RaycastImage::empty(intrinsics);
    raster::reference::raycast_mesh(image, intrinsics, positions, proxy.triangles, camera_from_proxy, 0.05);

    Image<glm::u8vec3> out = frame;
    for (size_t i = 0; i < out.pixels.size() && i < image.depth.size(); ++i) {
        if (image.depth[i] == 0.0 || image.triangle[i] >= proxy.triangles.size()) continue;
        const glm::uvec3 t = proxy.triangles[image.triangle[i]];
        const glm::dvec2 b = image.barycentric[i];
        const glm::dvec3 w = (1.0 - b.x - b.y) * glm::dvec3(weights[t.x]) + b.x * glm::dvec3(weights[t.y]) +
                             b.y * glm::dvec3(weights[t.z]);
        const double shade = 0.35 + 0.65 * std::abs(image.normal[i].z);
        const glm::dvec3 colour = 255.0 * shade * w;  // (torso, neck, head) → (red, green, blue)
        out.pixels[i] = glm::u8vec3(glm::clamp(0.35 * glm::dvec3(out.pixels[i]) + 0.65 * colour, 0.0, 255.0));
    }
    cv::Mat canvas(out.height, out.width, CV_8UC3, out.pixels.data());
    auto project = [&](const glm::dvec3& p) {
        const glm::dvec3 c = glm::dvec3(camera_from_proxy * glm::dvec4(p, 1.0));
        // Pixel centres are at +0.5 (engine convention); OpenCV's at integers.
        return cv::Point2d(intrinsics.fx * c.x / c.z + intrinsics.cx - 0.5, intrinsics.fy * c.y / c.z + intrinsics.cy - 0.5);
    };
    const auto& j = skeleton.rest_positions;
    for (uint32_t k = 1; k < io::joint_count; ++k)
        cv::line(canvas, project(j[k - 1]), project(j[k]), cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    for (const glm::dvec3& p : j) {
        cv::circle(canvas, project(p), 5, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);
        cv::circle(canvas, project(p), 4, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
    }
    if (truth)
        for (const glm::dvec3& p : truth->rest_positions)
            cv::circle(canvas, project(p), 7, cv::Scalar(255, 230, 0), 1, cv::LINE_AA);
    return out;
}

}  // namespace headon::body
