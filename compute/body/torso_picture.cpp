#include "compute/body/torso_picture.h"

#include <algorithm>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/io/atomic_file.h"
#include "engine/io/image_mat.h"
#include "engine/util/quoted.h"

namespace headon::body {

Image<glm::u8vec3> torso_overlay(const io::RgbdSourceFrame& frame, const Image<float>& drawn, bool color_registered) {
    const int w = drawn.width, h = drawn.height;
    Image<glm::u8vec3> out(w, h);
    const bool use_color = color_registered && frame.color.width == w && frame.color.height == h;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (use_color) {
                out.at(x, y) = frame.color.at(x, y);
                continue;
            }
            const uint16_t d = frame.depth_mm.contains(x, y) ? frame.depth_mm.at(x, y) : 0;
            // Grey by depth: 0.5 m white … 2.5 m dark; invalid black.
            const int v = d == 0 ? 0 : std::clamp(int(255.0 - (double(d) - 500.0) * 0.1), 40, 255);
            out.at(x, y) = glm::u8vec3(uint8_t(v));
        }
    const glm::vec3 tint(255, 140, 0);
    auto drawn_at = [&](int x, int y) { return drawn.contains(x, y) && drawn.at(x, y) > 0; };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (!drawn_at(x, y)) continue;
            const bool edge = !drawn_at(x - 1, y) || !drawn_at(x + 1, y) || !drawn_at(x, y - 1) || !drawn_at(x, y + 1);
            out.at(x, y) = edge ? glm::u8vec3(255, 60, 0) : glm::u8vec3(glm::mix(glm::vec3(out.at(x, y)), tint, 0.45f));
        }
    return out;
}

Result<void> write_torso_overlay(const std::filesystem::path& path, const io::RgbdSourceFrame& frame,
                                 const Image<float>& drawn_depth_m, bool color_registered) {
    const Image<glm::u8vec3> picture = torso_overlay(frame, drawn_depth_m, color_registered);
    cv::Mat bgr;
    cv::cvtColor(io::mat_view(picture), bgr, cv::COLOR_RGB2BGR);
    std::vector<uchar> bytes;
    const bool png = path.extension() == ".png";
    if (!cv::imencode(png ? ".png" : ".jpg", bgr, bytes, {png ? cv::IMWRITE_PNG_COMPRESSION : cv::IMWRITE_JPEG_QUALITY, png ? 6 : 85}))
        return make_error("cannot write " + quoted(path) + " (image encoding failed)");
    return io::write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace headon::body
