#pragma once
// Camera pixel formats → the engine's images. Conversions are the libraries' (OpenCV's cvtColor
// for YUV, libjpeg-turbo's TurboJPEG for MJPEG), never hand-written. YUV is read as V4L2 delivers
// it by default for these formats: BT.601, limited range (Y 16–235), which is what OpenCV's
// YUV2RGB_YUYV / _NV12 assume. Each function checks the buffer is large enough for the image and
// names the format in its error.
#include <cstddef>
#include <cstdint>
#include <string>

#include <glm/ext/vector_uint3_sized.hpp>

#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::capture {

// "YUYV", "MJPG", … from a V4L2 fourcc (non-printable bytes as '?').
std::string fourcc_name(uint32_t fourcc);

// Packed 4:2:2, Y0 U Y1 V; width even; `stride` bytes per row (≥ 2·width).
Result<Image<glm::u8vec3>> decode_yuyv(const uint8_t* data, size_t size, int width, int height, size_t stride);
// Semi-planar 4:2:0: `height` rows of Y, then height/2 rows of interleaved U V; width and height even.
Result<Image<glm::u8vec3>> decode_nv12(const uint8_t* data, size_t size, int width, int height, size_t stride);
// One JPEG image (Motion-JPEG frame). Its size must be width × height. Frames without Huffman
// tables (some UVC cameras omit them) decode with the standard tables, which libjpeg-turbo inserts.
Result<Image<glm::u8vec3>> decode_mjpeg(const uint8_t* data, size_t size, int width, int height);
// 16-bit little-endian depth (V4L2_PIX_FMT_Z16), raw units.
Result<Image<uint16_t>> decode_z16(const uint8_t* data, size_t size, int width, int height, size_t stride);

}  // namespace headon::capture
