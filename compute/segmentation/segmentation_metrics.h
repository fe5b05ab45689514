#pragma once
// Segmentation against ground-truth masks (docs/accuracy.md, "Segmentation"). Masks are CV_8U,
// nonzero = foreground; estimate and truth of a frame must have one size.
#include <vector>

#include <opencv2/core.hpp>

namespace headon::segmentation {

// |E ∩ T| / |E ∪ T|; 1 when both are empty (nothing to find, nothing found).
double mask_iou(const cv::Mat& estimate, const cv::Mat& truth);
// The mean of mask_iou over frames (0 frames: 0).
double mean_iou(const std::vector<cv::Mat>& estimate, const std::vector<cv::Mat>& truth);

// Temporal flicker: the mean over consecutive frame pairs (i, i+1) of
//     |(E_i ⊕ E_i+1) \ (T_i ⊕ T_i+1)| / ((|E_i| + |E_i+1|) / 2)
// — pixels whose estimated label changes while the true label does not, as a fraction of the
// estimated mask's mean size over the pair (⊕: symmetric difference). A pair whose estimates are
// both empty counts 0. Fewer than two frames: 0.
double flicker_pair(const cv::Mat& estimate_a, const cv::Mat& estimate_b, const cv::Mat& truth_a, const cv::Mat& truth_b);
double flicker(const std::vector<cv::Mat>& estimate, const std::vector<cv::Mat>& truth);

}  // namespace headon::segmentation
