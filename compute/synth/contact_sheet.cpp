#include "compute/synth/contact_sheet.h"

#include <algorithm>
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/io/atomic_file.h"

#include <cmath>

namespace headon::synth {

namespace {
constexpr int k_tile_width = 256;  // 0.4 of 640: four frames in 1024 px, the PNG under ~300 KB
}

ContactSheet::ContactSheet(uint32_t frame_count, uint32_t columns, std::string title) : m_title(std::move(title)) {
    const uint32_t n = std::min(frame_count, std::max(1u, columns));
    for (uint32_t i = 0; i < n; ++i)
        m_frames.push_back(n == 1 ? 0 : uint32_t((uint64_t(i) * (frame_count - 1) + (n - 1) / 2) / (n - 1)));
}

bool ContactSheet::wants(uint32_t frame) const { return std::find(m_frames.begin(), m_frames.end(), frame) != m_frames.end(); }

void ContactSheet::add(uint32_t frame, double time_s, const Image<glm::u8vec3>& colour, const Image<uint16_t>& depth_mm,
                       const std::vector<glm::dvec2>& landmarks, const std::vector<glm::dvec2>& pupils) {
    const cv::Mat rgb(colour.height, colour.width, CV_8UC3, const_cast<glm::u8vec3*>(colour.pixels.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::Mat small;
    const double scale = double(k_tile_width) / colour.width;
    cv::resize(bgr, small, cv::Size(k_tile_width, int(std::lround(colour.height * scale))), 0, 0, cv::INTER_AREA);
    // 7 bits per channel: the lowest bit is mostly sensor noise, and dropping it halves the PNG.
    small &= cv::Scalar(0xfe, 0xfe, 0xfe);
    char label[64];
    std::snprintf(label, sizeof(label), "frame %u  %.2f s", frame, time_s);
    cv::putText(small, label, cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);

    const cv::Mat depth(depth_mm.height, depth_mm.width, CV_16UC1, const_cast<uint16_t*>(depth_mm.pixels.data()));
    cv::Mat scaled(depth.size(), CV_8UC1), valid = depth > 0;
    depth.convertTo(scaled, CV_8UC1, 255.0 / 2100.0, -400.0 * 255.0 / 2100.0);  // 0.4 m → 0, 2.5 m → 255
    scaled = (scaled / 4) * 4;  // 64 levels (8 mm bands at the actor): keeps the sheet's PNG small
    cv::Mat false_colour;
    cv::applyColorMap(scaled, false_colour, cv::COLORMAP_TURBO);
    false_colour.setTo(cv::Scalar(0, 0, 0), ~valid);
    cv::Mat depth_small;
    cv::resize(false_colour, depth_small, small.size(), 0, 0, cv::INTER_NEAREST);
    // The ground-truth points on the depth tile, so the colour tile shows the portrait as written.
    for (const auto& p : landmarks) cv::circle(depth_small, cv::Point2d(p.x * scale - 0.5, p.y * scale - 0.5), 1, cv::Scalar(255, 255, 255), cv::FILLED);
    for (const auto& p : pupils) cv::circle(depth_small, cv::Point2d(p.x * scale - 0.5, p.y * scale - 0.5), 1, cv::Scalar(40, 40, 240), cv::FILLED);
    cv::putText(depth_small, "depth 0.4-2.5 m, landmarks", cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
    m_tile_w = small.cols, m_tile_h = small.rows;
    Tile tile{frame, std::vector<uint8_t>(small.data, small.data + small.total() * 3),
              std::vector<uint8_t>(depth_small.data, depth_small.data + depth_small.total() * 3)};
    m_tiles.push_back(std::move(tile));
}

Result<void> ContactSheet::write(const std::filesystem::path& path) const {
    if (m_tiles.empty()) return make_error("contact sheet " + path.string() + ": no frames were kept");
    const int title_h = 24;
    cv::Mat sheet(title_h + 2 * m_tile_h, int(m_tiles.size()) * m_tile_w, CV_8UC3, cv::Scalar(30, 30, 30));
    cv::putText(sheet, m_title, cv::Point(6, 17), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(230, 230, 230), 1, cv::LINE_AA);
    for (size_t i = 0; i < m_tiles.size(); ++i) {
        const cv::Mat colour(m_tile_h, m_tile_w, CV_8UC3, const_cast<uint8_t*>(m_tiles[i].colour_bgr.data()));
        const cv::Mat depth(m_tile_h, m_tile_w, CV_8UC3, const_cast<uint8_t*>(m_tiles[i].depth_bgr.data()));
        colour.copyTo(sheet(cv::Rect(int(i) * m_tile_w, title_h, m_tile_w, m_tile_h)));
        depth.copyTo(sheet(cv::Rect(int(i) * m_tile_w, title_h + m_tile_h, m_tile_w, m_tile_h)));
    }
    std::vector<unsigned char> bytes;
    try {
        if (!cv::imencode(".png", sheet, bytes, {cv::IMWRITE_PNG_COMPRESSION, 9}))
            return make_error("cannot write " + path.string() + " (OpenCV could not encode a PNG)");
    } catch (const cv::Exception& e) {
        return make_error("cannot write " + path.string() + " (OpenCV: " + e.what() + ")");
    }
    return io::write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace headon::synth
