#include "engine/capture/pixel_decode.h"

#include <cstring>
#include <memory>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <turbojpeg.h>

namespace headon::capture {
namespace {

Result<void> check_size(const char* format, size_t size, size_t needed, int width, int height) {
    if (width <= 0 || height <= 0) return make_error(std::string(format) + ": image size " + std::to_string(width) + "x" + std::to_string(height) + " is not positive");
    if (size < needed)
        return make_error(std::string(format) + ": buffer of " + std::to_string(size) + " bytes is too small for " +
                          std::to_string(width) + "x" + std::to_string(height) + " (" + std::to_string(needed) + " needed)");
    return {};
}

Result<Image<glm::u8vec3>> from_mat(const cv::Mat& rgb) {
    Image<glm::u8vec3> image(rgb.cols, rgb.rows);
    for (int y = 0; y < rgb.rows; ++y) std::memcpy(&image.at(0, y), rgb.ptr(y), size_t(rgb.cols) * 3);
    return image;
}

}  // namespace

std::string fourcc_name(uint32_t fourcc) {
    std::string s(4, '?');
    for (int i = 0; i < 4; ++i) {
        const char c = char((fourcc >> (8 * i)) & 0xff);
        s[size_t(i)] = c >= 32 && c < 127 ? c : '?';
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

Result<Image<glm::u8vec3>> decode_yuyv(const uint8_t* data, size_t size, int width, int height, size_t stride) {
    if (width % 2) return make_error("YUYV: width " + std::to_string(width) + " is odd");
    if (stride < size_t(width) * 2) return make_error("YUYV: bytes per line " + std::to_string(stride) + " < 2 x width");
    if (auto ok = check_size("YUYV", size, stride * size_t(height - 1) + size_t(width) * 2, width, height); !ok) return ok.error();
    const cv::Mat yuyv(height, width, CV_8UC2, const_cast<uint8_t*>(data), stride);
    cv::Mat rgb;
    cv::cvtColor(yuyv, rgb, cv::COLOR_YUV2RGB_YUYV);
    return from_mat(rgb);
}

Result<Image<glm::u8vec3>> decode_nv12(const uint8_t* data, size_t size, int width, int height, size_t stride) {
    if (width % 2 || height % 2) return make_error("NV12: size " + std::to_string(width) + "x" + std::to_string(height) + " is not even");
    if (stride < size_t(width)) return make_error("NV12: bytes per line " + std::to_string(stride) + " < width");
    if (auto ok = check_size("NV12", size, stride * size_t(height) * 3 / 2, width, height); !ok) return ok.error();
    // OpenCV reads NV12 as one (3/2·height)×width plane with the given stride.
    const cv::Mat nv12(height * 3 / 2, width, CV_8UC1, const_cast<uint8_t*>(data), stride);
    cv::Mat rgb;
    cv::cvtColor(nv12, rgb, cv::COLOR_YUV2RGB_NV12);
    return from_mat(rgb);
}

Result<Image<glm::u8vec3>> decode_mjpeg(const uint8_t* data, size_t size, int width, int height) {
    if (size < 4 || data[0] != 0xFF || data[1] != 0xD8) return make_error("MJPEG: frame of " + std::to_string(size) + " bytes does not start with a JPEG SOI marker");
    std::unique_ptr<void, int (*)(tjhandle)> handle(tjInitDecompress(), tjDestroy);
    if (!handle) return make_error("MJPEG: cannot create a TurboJPEG decompressor");
    int w = 0, h = 0, subsampling = 0, colorspace = 0;
    if (tjDecompressHeader3(handle.get(), data, static_cast<unsigned long>(size), &w, &h, &subsampling, &colorspace) != 0)
        return make_error(std::string("MJPEG: corrupt frame header: ") + tjGetErrorStr2(handle.get()));
    if (w != width || h != height)
        return make_error("MJPEG: frame is " + std::to_string(w) + "x" + std::to_string(h) + ", the negotiated size is " +
                          std::to_string(width) + "x" + std::to_string(height));
    Image<glm::u8vec3> image(width, height);
    if (tjDecompress2(handle.get(), data, static_cast<unsigned long>(size), reinterpret_cast<unsigned char*>(image.pixels.data()),
                      width, width * 3, height, TJPF_RGB, 0) != 0) {
        // Warnings (a truncated frame that still produced pixels) are errors here: a camera frame
        // with a grey bottom half is worse than a dropped one.
        return make_error(std::string("MJPEG: corrupt frame: ") + tjGetErrorStr2(handle.get()));
    }
    return image;
}

Result<Image<uint16_t>> decode_z16(const uint8_t* data, size_t size, int width, int height, size_t stride) {
    if (stride < size_t(width) * 2) return make_error("Z16: bytes per line " + std::to_string(stride) + " < 2 x width");
    if (auto ok = check_size("Z16", size, stride * size_t(height - 1) + size_t(width) * 2, width, height); !ok) return ok.error();
    Image<uint16_t> depth(width, height);
    for (int y = 0; y < height; ++y) {
        const uint8_t* row = data + stride * size_t(y);
        for (int x = 0; x < width; ++x) depth.at(x, y) = uint16_t(row[2 * x] | (row[2 * x + 1] << 8));
    }
    return depth;
}

}  // namespace headon::capture
