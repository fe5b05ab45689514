#include "compute/landmarks/face_landmarks.h"

#include <algorithm>
#include <cmath>

namespace headon::landmarks {

double box_iou(const FaceBox& a, const FaceBox& b) {
    const FaceBox overlap{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
    const double inter = overlap.area();
    const double united = a.area() + b.area() - inter;
    return united > 0 ? inter / united : 0.0;
}

FaceBox bounding_box(const LandmarkPoints& points) {
    FaceBox box{points[0].x, points[0].y, points[0].x, points[0].y};
    for (const glm::dvec2& p : points) {
        box.x0 = std::min(box.x0, p.x), box.y0 = std::min(box.y0, p.y);
        box.x1 = std::max(box.x1, p.x), box.y1 = std::max(box.y1, p.y);
    }
    return box;
}

GreyImage to_grey(const Image<glm::u8vec3>& rgb) {
    GreyImage grey(rgb.width, rgb.height);
    for (size_t i = 0; i < rgb.pixels.size(); ++i) grey.pixels[i] = luma(rgb.pixels[i]);
    return grey;
}

}  // namespace headon::landmarks
