#include "compute/facefit/face_fit_picture.h"

#include <opencv2/imgproc.hpp>

#include "compute/facefit/face_fit_eval.h"
#include "compute/raster/raster_reference.h"

namespace headon::facefit {

Image<glm::u8vec3> face_fit_picture(const Image<glm::u8vec3>& frame, const face::FaceModel& model,
                                    const std::vector<glm::dvec3>& posed, const Intrinsics& intrinsics,
                                    const glm::dmat4& camera_from_proxy, const landmarks::LandmarkPoints& detected) {
    std::vector<glm::uvec3> triangles;
    if (const face::FaceRegion* r = model.region("narrow_face_area"))
        for (uint32_t t = r->triangle_begin; t < r->triangle_end && t < model.triangles.size(); ++t)
            triangles.push_back(model.triangles[t]);
    raster::reference::RaycastImage image = raster::reference::RaycastImage::empty(intrinsics);
    raster::reference::raycast_mesh(image, intrinsics, posed, triangles, camera_from_proxy, 0.05);

    Image<glm::u8vec3> out = frame;
    for (size_t i = 0; i < out.pixels.size() && i < image.depth.size(); ++i) {
        if (image.depth[i] == 0.0) continue;
        const double shade = 0.25 + 0.75 * std::abs(image.normal[i].z);
        const glm::dvec3 face = glm::dvec3(120, 170, 255) * shade;
        out.pixels[i] = glm::u8vec3(glm::clamp(0.45 * glm::dvec3(out.pixels[i]) + 0.55 * face, 0.0, 255.0));
    }
    cv::Mat canvas(out.height, out.width, CV_8UC3, out.pixels.data());
    auto dot = [&](const glm::dvec2& p, const cv::Scalar& colour) {
        // Pixel centres are at +0.5 (engine convention); OpenCV's at integers.
        cv::circle(canvas, cv::Point2d(p.x - 0.5, p.y - 0.5), 2, colour, cv::FILLED, cv::LINE_AA);
    };
    for (const glm::dvec2& p : detected) dot(p, cv::Scalar(40, 220, 40));
    for (const glm::dvec2& p : project_landmarks(model, posed, intrinsics, camera_from_proxy))
        dot(p, cv::Scalar(230, 40, 40));
    return out;
}

}  // namespace headon::facefit
