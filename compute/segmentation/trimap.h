#pragma once
// The GrabCut trimap of one frame (paper §5.1): sure foreground and background by erosion and
// dilation of the re-projected proxy, and in the band between them probable foreground or
// background by comparing the frame with the empty scene — in the HSV cone for colour, and by depth
// where the sensor gives it (a sample well in front of the background is the actor).
//
// Labels are OpenCV's GrabCut classes: cv::GC_BGD (0) sure background, cv::GC_FGD (1) sure
// foreground, cv::GC_PR_BGD (2) probable background, cv::GC_PR_FGD (3) probable foreground.
#include <vector>

#include <opencv2/core.hpp>

#include "compute/segmentation/segmentation_params.h"

namespace headon::segmentation {

// The empty scene: colour (CV_8UC3, RGB) and depth (CV_32F metres, 0 = invalid; empty: no depth).
struct BackgroundModel {
    cv::Mat colour;
    cv::Mat depth_m;
};

// The per-pixel median of a recording of the empty scene (its sensor noise averaged out; a frame
// with a passer-by outvoted): colour per channel; depth over the valid samples only, 0 where fewer
// than half of the frames have one. `depth_m` may be empty (no depth). Frames must share one size.
BackgroundModel median_background(const std::vector<cv::Mat>& colour, const std::vector<cv::Mat>& depth_m);

// RGB8 → the HSV cone (S·V·cos H, S·V·sin H, V), CV_32FC3 in [−1, 1] × [−1, 1] × [0, 1]: Euclidean
// distance there compares hue only as far as a colour is saturated and bright, so the undefined hue
// of greys and the 0°/360° wrap never produce a false difference.
cv::Mat hsv_cone(const cv::Mat& rgb8);

// 255 where the frame looks like foreground against the empty scene, 0 elsewhere: depth decides
// where frame and background both have a valid sample (more than depth_margin_m in front → 255),
// the HSV-cone distance (> hsv_threshold → 255) elsewhere; then an opening and a closing of radius
// cleanup_px remove isolated pixels and pin-holes. `depth_m` / `background.depth_m` may be empty.
cv::Mat foreground_evidence(const cv::Mat& frame_cone, const cv::Mat& depth_m, const cv::Mat& background_cone,
                            const cv::Mat& background_depth_m, const SegmentationParams& params);

// The trimap from the proxy's coverage (CV_8U, nonzero = covered) and the evidence above: outside
// the dilation sure background; inside the erosion sure foreground, except a pixel whose valid
// depth lies at the background (the proxy is too wide there) which becomes probable background;
// in the band probable foreground or background by the evidence.
cv::Mat make_trimap(const cv::Mat& proxy_mask, const cv::Mat& evidence, const cv::Mat& depth_m,
                    const cv::Mat& background_depth_m, const SegmentationParams& params);

// A disc-shaped structuring element of the given radius (radius 0: a single pixel).
cv::Mat disc(int radius);

}  // namespace headon::segmentation
