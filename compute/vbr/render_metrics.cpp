#include "compute/vbr/render_metrics.h"

#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/quality/qualityssim.hpp>

namespace headon::vbr {

namespace {

cv::Mat l2_distance(const cv::Mat& truth, const cv::Mat& rendered) {
    cv::Mat a, b, diff, squared, distance;
    truth.convertTo(a, CV_32FC3, 1.0 / 255.0);
    rendered.convertTo(b, CV_32FC3, 1.0 / 255.0);
    cv::subtract(a, b, diff);
    cv::multiply(diff, diff, squared);
    cv::transform(squared, distance, cv::Matx13f(1, 1, 1));  // Σ over channels
    cv::sqrt(distance, distance);
    return distance;
}

}  // namespace

cv::Mat portrait_region(const cv::Mat& foreground, int margin_px) {
    cv::Mat region;
    cv::dilate(foreground > 0, region, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * margin_px + 1, 2 * margin_px + 1)));
    return region;
}

ImageErrors compare_images(const cv::Mat& truth, const cv::Mat& rendered, const cv::Mat& region) {
    CV_Assert(truth.type() == CV_8UC3 && rendered.type() == CV_8UC3 && truth.size() == rendered.size() &&
              region.size() == truth.size() && region.type() == CV_8U);
    ImageErrors e;
    e.pixels = size_t(cv::countNonZero(region));
    if (e.pixels == 0) return e;
    const cv::Mat distance = l2_distance(truth, rendered);
    e.l2_mean = cv::mean(distance, region)[0];
    cv::Mat squared;
    cv::multiply(distance, distance, squared);
    const double mse = cv::mean(squared, region)[0] / 3.0;
    e.psnr_db = mse > 0 ? 10.0 * std::log10(1.0 / mse) : INFINITY;
    cv::Mat map;
    cv::quality::QualitySSIM::compute(truth, rendered, map);
    const cv::Scalar per_channel = cv::mean(map, region);
    e.ssim = (per_channel[0] + per_channel[1] + per_channel[2]) / 3.0;
    return e;
}

cv::Mat error_heat_map(const cv::Mat& truth, const cv::Mat& rendered, const cv::Mat& region, double full_scale) {
    cv::Mat scaled, bgr, rgb;
    l2_distance(truth, rendered).convertTo(scaled, CV_8U, 255.0 / full_scale);
    cv::applyColorMap(scaled, bgr, cv::COLORMAP_JET);
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    cv::Mat out = cv::Mat::zeros(rgb.size(), rgb.type());
    rgb.copyTo(out, region);
    return out;
}

}  // namespace headon::vbr
