#pragma once
// Writing the lossless image files of the sequence format: 16-bit grey PNG (depth), 8-bit RGB PNG
// (colour) through OpenCV, and one-channel float32 OpenEXR (depth in metres) through OpenEXR.
// Each write goes to PATH directly (the sequence writer makes a whole folder atomic); a failed
// write removes what it left. Nothing here throws; errors name the file.
#include <cstdint>
#include <filesystem>

#include <glm/ext/vector_uint3_sized.hpp>

#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::io {

Result<void> write_png_u16(const std::filesystem::path& path, const Image<uint16_t>& image);
Result<void> write_png_rgb(const std::filesystem::path& path, const Image<glm::u8vec3>& image);
// 8-bit grey (masks, alpha mattes).
Result<void> write_png_grey(const std::filesystem::path& path, const Image<uint8_t>& image);

// One FLOAT channel named "Z", ZIP-compressed (lossless), so every float reads back bit for bit.
Result<void> write_exr_depth(const std::filesystem::path& path, const Image<float>& metres);

// Reads a one-channel float32 EXR (any channel name). Errors: missing or corrupt file, more or
// fewer than one channel, a channel that is not FLOAT (half would silently lose precision).
Result<Image<float>> read_exr_depth(const std::filesystem::path& path);

}  // namespace headon::io
