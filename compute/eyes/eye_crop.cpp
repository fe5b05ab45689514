#include "compute/eyes/eye_crop.h"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <opencv2/imgproc.hpp>

namespace headon::eyes {

namespace {

nlohmann::json vec_json(const glm::dvec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

}  // namespace

nlohmann::json EyeCropGeometry::to_json() const {
    return {{"frame", "proxy (the first body camera), metres"},
            {"center", vec_json(center)}, {"x_axis", vec_json(x_axis)}, {"y_axis", vec_json(y_axis)},
            {"right_eye", vec_json(right_eye)}, {"left_eye", vec_json(left_eye)},
            {"pixel_m", pixel_m}, {"width", width}, {"height", height},
            {"pixel_to_point", "center + ((i + 0.5 - width/2)·x_axis + (j + 0.5 - height/2)·y_axis)·pixel_m"}};
}

Result<EyeCropGeometry> make_crop_geometry(const std::array<glm::dvec3, k_eye_landmarks>& points,
                                           const glm::dmat4& camera_from_proxy, int width) {
    EyeCropGeometry g;
    for (int i = 0; i < 6; ++i) g.right_eye += points[size_t(i)] / 6.0, g.left_eye += points[size_t(i) + 6] / 6.0;
    const double distance = glm::length(g.left_eye - g.right_eye);
    if (!(distance > 1e-3)) return make_error("the two eyes' landmarks coincide: no eye crop");
    g.center = 0.5 * (g.left_eye + g.right_eye);
    g.x_axis = (g.left_eye - g.right_eye) / distance;
    // The plane faces the camera the landmarks were seen from: its normal is the direction from the
    // centre to that camera, made orthogonal to x; y = x × (toward camera) points down the face.
    const glm::dvec3 camera_in_proxy(glm::inverse(camera_from_proxy) * glm::dvec4(0, 0, 0, 1));
    glm::dvec3 toward = camera_in_proxy - g.center;
    toward -= glm::dot(toward, g.x_axis) * g.x_axis;
    if (!(glm::length(toward) > 1e-6)) return make_error("the eye crop plane is edge-on to the camera");
    toward = glm::normalize(toward);
    g.y_axis = glm::normalize(glm::cross(g.x_axis, toward));
    g.width = width;
    g.pixel_m = k_crop_width_per_eye_distance * distance / double(width);
    g.height = std::max(1, int(std::lround(k_crop_height_per_eye_distance * distance / g.pixel_m)));
    return g;
}

Result<std::array<glm::dvec3, k_eye_landmarks>> lift_points(const std::array<glm::dvec2, k_eye_landmarks>& pixels,
                                                            const Image<float>& depth_m, const Intrinsics& k,
                                                            const glm::dmat4& camera_from_proxy) {
    std::array<glm::dvec3, k_eye_landmarks> out{};
    const glm::dmat4 proxy_from_camera = glm::inverse(camera_from_proxy);
    for (size_t p = 0; p < pixels.size(); ++p) {
        const int x0 = int(std::floor(pixels[p].x)), y0 = int(std::floor(pixels[p].y));
        double z = 0, best = 1e9;
        for (int dy = -3; dy <= 3; ++dy)
            for (int dx = -3; dx <= 3; ++dx) {
                const int x = x0 + dx, y = y0 + dy;
                if (!depth_m.contains(x, y) || depth_m.at(x, y) <= 0) continue;
                const double d2 = dx * dx + dy * dy;
                if (d2 < best) best = d2, z = depth_m.at(x, y);
            }
        if (z <= 0)
            return make_error("eye landmark " + std::to_string(k_first_eye_landmark + int(p)) +
                              " lies off the proxy (no proxy depth within 3 pixels)");
        const glm::dvec3 camera((pixels[p].x - k.cx) / k.fx * z, (pixels[p].y - k.cy) / k.fy * z, z);
        out[p] = glm::dvec3(proxy_from_camera * glm::dvec4(camera, 1.0));
    }
    return out;
}

Image<glm::vec3> crop_eyes(const Image<glm::u8vec3>& image, const Intrinsics& k, const EyeCropGeometry& g,
                           const glm::dmat4& camera_from_proxy) {
    cv::Mat map_x(g.height, g.width, CV_32F), map_y(g.height, g.width, CV_32F);
    for (int j = 0; j < g.height; ++j)
        for (int i = 0; i < g.width; ++i) {
            const glm::dvec3 point = g.center + ((i + 0.5 - 0.5 * g.width) * g.x_axis + (j + 0.5 - 0.5 * g.height) * g.y_axis) * g.pixel_m;
            const glm::dvec3 c(camera_from_proxy * glm::dvec4(point, 1.0));
            // OpenCV's remap samples pixel centres at integers; the engine's are at +0.5.
            map_x.at<float>(j, i) = c.z > 0 ? float(k.fx * c.x / c.z + k.cx - 0.5) : -1e6f;
            map_y.at<float>(j, i) = c.z > 0 ? float(k.fy * c.y / c.z + k.cy - 0.5) : -1e6f;
        }
    const cv::Mat source(image.height, image.width, CV_8UC3, const_cast<glm::u8vec3*>(image.pixels.data()));
    // Bilinear sampling of 8-bit values would round to 8 bits again; sample in float.
    cv::Mat source_f, sampled;
    source.convertTo(source_f, CV_32FC3, 1.0 / 255.0);
    cv::remap(source_f, sampled, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
    Image<glm::vec3> out(g.width, g.height);
    for (int j = 0; j < g.height; ++j)
        for (int i = 0; i < g.width; ++i) {
            const cv::Vec3f v = sampled.at<cv::Vec3f>(j, i);
            out.at(i, j) = {v[0], v[1], v[2]};
        }
    return out;
}

std::vector<float> appearance_vector(const Image<glm::vec3>& crop) {
    std::vector<float> out;
    out.reserve(size_t(crop.width / 2) * size_t(crop.height / 2) * 3);
    for (int j = 0; j + 1 < crop.height; j += 2)
        for (int i = 0; i + 1 < crop.width; i += 2) {
            const glm::vec3 s = 0.25f * (crop.at(i, j) + crop.at(i + 1, j) + crop.at(i, j + 1) + crop.at(i + 1, j + 1));
            out.insert(out.end(), {s.x, s.y, s.z});
        }
    return out;
}

}  // namespace headon::eyes
