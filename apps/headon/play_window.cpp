#include "apps/headon/play_window.h"

#include <cstdlib>

#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

namespace headon::cli {

namespace {

constexpr double kNearM = 0.4, kFarM = 4.0;

bool has_display() {
    for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY"})
        if (const char* value = std::getenv(name); value && *value) return true;
    return false;
}

cv::Mat color_bgr(const capture::ColorFrame& c) {
    cv::Mat rgb(c.rgb.height, c.rgb.width, CV_8UC3, const_cast<glm::u8vec3*>(c.rgb.pixels.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    return bgr;
}

// Near is warm, far is cool (TURBO reversed), invalid depth black.
cv::Mat depth_bgr(const capture::DepthFrame& d, double unit_m) {
    cv::Mat raw(d.depth.height, d.depth.width, CV_16UC1, const_cast<uint16_t*>(d.depth.pixels.data()));
    cv::Mat scaled;
    raw.convertTo(scaled, CV_8UC1, -255.0 * unit_m / (kFarM - kNearM), 255.0 * kFarM / (kFarM - kNearM));
    cv::Mat bgr;
    cv::applyColorMap(scaled, bgr, cv::COLORMAP_TURBO);
    bgr.setTo(cv::Scalar::all(0), raw == 0);
    return bgr;
}

}  // namespace

Result<std::unique_ptr<PlayWindow>> PlayWindow::open(const std::string& title, double depth_unit_m) {
    if (!has_display()) return make_error("--show needs a display (neither DISPLAY nor WAYLAND_DISPLAY is set; try xvfb-run)");
    try {
        cv::namedWindow(title, cv::WINDOW_AUTOSIZE);
    } catch (const cv::Exception& e) {
        return make_error("--show: cannot open a window: " + std::string(e.what()));
    }
    return std::unique_ptr<PlayWindow>(new PlayWindow(title, depth_unit_m));
}

PlayWindow::~PlayWindow() {
    try {
        cv::destroyWindow(m_title);
    } catch (const cv::Exception&) {
        // The user closed it already.
    }
}

bool PlayWindow::show(const capture::CapturedFrame& frame) {
    std::vector<cv::Mat> parts;
    if (frame.color) parts.push_back(color_bgr(*frame.color));
    if (frame.depth) parts.push_back(depth_bgr(*frame.depth, m_depth_unit_m));
    if (parts.empty()) return true;
    // Side by side needs one height: the depth part is resized to the colour's.
    for (cv::Mat& part : parts)
        if (part.rows != parts.front().rows)
            cv::resize(part, part, cv::Size(part.cols * parts.front().rows / part.rows, parts.front().rows));
    cv::Mat canvas;
    cv::hconcat(parts, canvas);
    cv::imshow(m_title, canvas);
    ++m_shown;
    const int key = cv::waitKey(1);
    if (key == 'q' || key == 27) return false;
    // The window's close button: highgui reports the window as no longer visible.
    return cv::getWindowProperty(m_title, cv::WND_PROP_VISIBLE) >= 1.0;
}

}  // namespace headon::cli
