#pragma once
// Reading depth and colour images from files (OpenCV decodes; these wrappers own the checks).
// Contract: nothing here throws. Every failure is an Error whose reason names the file, so a user
// handed "corrupt PNG" knows which of thousands of frames it was.
#include <cstdint>
#include <filesystem>

#include <glm/ext/vector_uint3_sized.hpp>

#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::io {

// A 16-bit single-channel PNG, raw values (the unit is the dataset's; usually millimetres, 0 = invalid).
// Errors: missing file, not a regular file, unreadable, not a PNG, corrupt or truncated PNG,
// any type other than 16-bit single-channel (e.g. an 8-bit or RGB PNG is refused, never rescaled).
Result<Image<uint16_t>> read_depth_png(const std::filesystem::path& path);

// Any colour image OpenCV can decode (JPEG, PNG, ...), as 8-bit RGB (OpenCV's BGR is swapped here,
// once, so no caller has to remember). Grey images are expanded to three equal channels, alpha is
// dropped, 16-bit images are reduced to 8 bits by OpenCV's IMREAD_COLOR rules.
// Errors: missing file, not a regular file, unreadable, undecodable, truncated JPEG (which OpenCV
// alone would return as a full-size image with a grey bottom).
Result<Image<glm::u8vec3>> read_color(const std::filesystem::path& path);

// An 8-bit single-channel PNG (a mask or an alpha matte: 0 = background … 255 = foreground).
// Errors: missing file, not a PNG, corrupt or truncated, any other type (RGB, 16-bit) — refused,
// never converted.
Result<Image<uint8_t>> read_grey_png(const std::filesystem::path& path);

// Ok when width × height equals the expected size; otherwise an error naming the file and both sizes,
// e.g. "'a/depth.png' is 320x240, expected 640x480".
Result<void> check_image_size(const std::filesystem::path& path, int width, int height,
                              int expected_width, int expected_height);

template <class T>
Result<void> check_image_size(const std::filesystem::path& path, const Image<T>& image,
                              int expected_width, int expected_height) {
    return check_image_size(path, image.width, image.height, expected_width, expected_height);
}

}  // namespace headon::io
