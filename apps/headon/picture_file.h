#pragma once
// The pictures the commands write for a person to open (side-by-side sheets, `--picture`): a BGR
// (OpenCV's order) 8-bit image encoded as PNG and written atomically (engine/io/atomic_file.h).
#include <filesystem>

#include <opencv2/core.hpp>

#include "engine/util/result.h"

namespace headon::cli {

// Errors name the file: an image OpenCV cannot encode, a folder that cannot be written.
Result<void> write_picture_png(const std::filesystem::path& path, const cv::Mat& bgr);

}  // namespace headon::cli
