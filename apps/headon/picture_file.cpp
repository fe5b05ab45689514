#include "apps/headon/picture_file.h"

#include <string_view>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "engine/io/atomic_file.h"
#include "engine/util/quoted.h"

namespace headon::cli {

Result<void> write_picture_png(const std::filesystem::path& path, const cv::Mat& bgr) {
    std::vector<uchar> png;
    if (bgr.empty() || !cv::imencode(".png", bgr, png)) return make_error("cannot encode the picture for " + quoted(path));
    return io::write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace headon::cli
