#pragma once
// How close a rendered frame is to the true one (`headon eval render`, issue 10 item 5), over the
// portrait region: the true foreground (the studio's mask) dilated by `margin_px`, so that a
// silhouette drawn too wide or too narrow counts as well.
//   l2_mean   mean over the region of the per-pixel Euclidean RGB distance, colours in [0, 1] (the
//             paper's "mean ℓ2 RGB error"; it can reach √3 — divide by √3 for a [0, 1]-normalised one)
//   psnr_db   10 log10(1 / MSE), MSE over the region's pixels and channels, colours in [0, 1]
//   ssim      OpenCV's SSIM map (opencv_contrib quality, 11 × 11 Gaussian window, 8-bit constants)
//             averaged over the region and the three channels
#include <opencv2/core.hpp>

namespace headon::vbr {

struct ImageErrors {
    double l2_mean = 0, psnr_db = 0, ssim = 0;
    size_t pixels = 0;  // in the region
};

cv::Mat portrait_region(const cv::Mat& foreground, int margin_px = 10);

// `truth`, `rendered` CV_8UC3 of one size; `region` CV_8U (non-zero = in).
ImageErrors compare_images(const cv::Mat& truth, const cv::Mat& rendered, const cv::Mat& region);

// Per-pixel ℓ2 RGB distance in false colour (OpenCV's JET, 0 → dark blue, ≥ `full_scale` → dark red),
// outside the region dimmed to black. CV_8UC3 RGB.
cv::Mat error_heat_map(const cv::Mat& truth, const cv::Mat& rendered, const cv::Mat& region, double full_scale = 0.3);

}  // namespace headon::vbr
