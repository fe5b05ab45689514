#pragma once
// 68 facial landmarks in iBUG 300-W order (jaw 0–16, brows 17–26, nose 27–35, eyes 36–47, mouth
// 48–67), in colour-image pixels with the engine's convention (engine/util/camera.h): pixel (i, j)
// covers [i, i+1) × [j, j+1), its centre is (i + 0.5, j + 0.5). The synthetic studio's
// `landmarks_2d` use the same convention, so a detection and the ground truth compare directly.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/ext/vector_double2.hpp>
#include <glm/geometric.hpp>
#include <glm/ext/vector_uint3_sized.hpp>

#include "engine/util/image.h"

namespace headon::landmarks {

inline constexpr int kLandmarkCount = 68;
// The outer eye corners (subject's right eye, left eye): the NME normaliser.
inline constexpr int kOuterEyeRight = 36, kOuterEyeLeft = 45;
// Points 0–16 follow the visible jaw contour in iBUG's annotation, so they move along the face's
// outline with the pose; 17–67 are anatomical points (brows, nose, eyes, mouth).
inline constexpr int kFirstInnerLandmark = 17;

using LandmarkPoints = std::array<glm::dvec2, kLandmarkCount>;

// An axis-aligned box in the same pixel convention (continuous coordinates, max exclusive).
struct FaceBox {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    double width() const { return x1 - x0; }
    double height() const { return y1 - y0; }
    glm::dvec2 center() const { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
    double area() const { return width() > 0 && height() > 0 ? width() * height() : 0.0; }
};

// Intersection over union; 0 when either box is empty.
double box_iou(const FaceBox& a, const FaceBox& b);
// The tight bounding box of the points.
FaceBox bounding_box(const LandmarkPoints& points);

// A face found by a detector's search: the box in the detector's own framing convention (what its
// landmark fit expects) and its score (detector-specific, larger is more certain).
struct FaceDetection {
    FaceBox box;
    double score = 0;
};

// A grey (luma) image: what the landmark detectors look at.
using GreyImage = Image<uint8_t>;
// ITU-R BT.601 luma, rounded: the one grey every landmark input is converted by.
inline uint8_t luma(glm::u8vec3 c) { return uint8_t(0.299 * c.r + 0.587 * c.g + 0.114 * c.b + 0.5); }
GreyImage to_grey(const Image<glm::u8vec3>& rgb);

}  // namespace headon::landmarks
