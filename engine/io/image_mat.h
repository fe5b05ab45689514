#pragma once
// Engine images ↔ OpenCV matrices, for the stages that hand images to OpenCV (GrabCut, remap,
// video writing, metrics). mat_view wraps the pixels without copying (the image must outlive the
// view; clone() for a copy); the *_image functions copy a matrix into an engine image.
#include <cstdint>
#include <cstring>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "engine/util/image.h"

namespace headon::io {

inline cv::Mat mat_view(const Image<glm::u8vec3>& image) {
    return cv::Mat(image.height, image.width, CV_8UC3, const_cast<glm::u8vec3*>(image.pixels.data()));
}
inline cv::Mat mat_view(const Image<uint8_t>& image) {
    return cv::Mat(image.height, image.width, CV_8U, const_cast<uint8_t*>(image.pixels.data()));
}

// `rgb`: CV_8UC3 (RGB order); `grey`: CV_8U.
inline Image<glm::u8vec3> rgb_image(const cv::Mat& rgb) {
    CV_Assert(rgb.type() == CV_8UC3);
    Image<glm::u8vec3> image(rgb.cols, rgb.rows);
    for (int y = 0; y < rgb.rows; ++y) std::memcpy(&image.pixels[size_t(y) * size_t(rgb.cols)], rgb.ptr(y), size_t(rgb.cols) * 3);
    return image;
}
inline Image<uint8_t> grey_image(const cv::Mat& grey) {
    CV_Assert(grey.type() == CV_8U);
    Image<uint8_t> image(grey.cols, grey.rows);
    for (int y = 0; y < grey.rows; ++y) std::memcpy(&image.pixels[size_t(y) * size_t(grey.cols)], grey.ptr(y), size_t(grey.cols));
    return image;
}

}  // namespace headon::io
