#pragma once
// The normalised eye crop: a rectangle on a plane fixed to the head (the proxy frame), spanning
// both eyes, sampled into a small image at every frame's head pose. Because the rectangle moves
// with the head, a crop pixel shows the same point of the face in every frame, so crops of one
// gaze class line up (their per-pixel median is the class's texture) and crops differ only where
// the eyes (gaze, lids) changed — what gaze_segmentation.h looks at.
#include <array>

#include <glm/ext/matrix_double4x4.hpp>
#include <glm/ext/vector_double2.hpp>
#include <glm/ext/vector_double3.hpp>
#include <glm/ext/vector_float3.hpp>
#include <glm/ext/vector_uint3_sized.hpp>
#include <nlohmann/json.hpp>

#include "engine/util/camera.h"
#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::eyes {

// The 12 eye landmarks, iBUG 36–41 (the subject's right eye, image left) and 42–47.
inline constexpr int k_first_eye_landmark = 36, k_eye_landmarks = 12;

struct EyeCropGeometry {
    // In the proxy frame (metres): the midpoint of the two eye centres, the crop's x axis (from the
    // subject's right eye to the left, image right at the calibration pose), y axis (down), and
    // each eye's centre (mean of its six landmarks).
    glm::dvec3 center{0}, x_axis{1, 0, 0}, y_axis{0, 1, 0}, right_eye{0}, left_eye{0};
    double pixel_m = 0;  // crop pixel size on the plane
    int width = 0, height = 0;
    nlohmann::json to_json() const;
};

// Crop width over the eye-centre distance, height over it: both eyes with their lids, not the brows.
inline constexpr double k_crop_width_per_eye_distance = 1.7, k_crop_height_per_eye_distance = 0.6;

// From the 12 eye landmarks lifted into the proxy frame and the pose they were seen at (the plane
// faces that camera). `width` crop pixels across. Errors: coincident eye centres.
Result<EyeCropGeometry> make_crop_geometry(const std::array<glm::dvec3, k_eye_landmarks>& eye_points_proxy,
                                           const glm::dmat4& camera_from_proxy, int width);

// Lifts image points (pixels, +0.5 centres) onto a drawn depth image (metres, 0 = empty) and into
// the proxy frame. A point over an empty pixel takes the nearest drawn depth within 3 pixels; an
// error names the point when there is none.
Result<std::array<glm::dvec3, k_eye_landmarks>> lift_points(const std::array<glm::dvec2, k_eye_landmarks>& pixels,
                                                            const Image<float>& depth_m, const Intrinsics& k,
                                                            const glm::dmat4& camera_from_proxy);

// The crop of `image` (RGB) at `camera_from_proxy`: each crop pixel's point on the plane projected
// into the image and sampled bilinearly; linear values 0…1. Points outside the image read black.
Image<glm::vec3> crop_eyes(const Image<glm::u8vec3>& image, const Intrinsics& k, const EyeCropGeometry& geometry,
                           const glm::dmat4& camera_from_proxy);

// What the segmentation compares: the crop averaged over 2 × 2 pixels (sensor noise down by half;
// the iris, ~4 crop pixels across, survives), RGB, flattened.
std::vector<float> appearance_vector(const Image<glm::vec3>& crop);

}  // namespace headon::eyes
