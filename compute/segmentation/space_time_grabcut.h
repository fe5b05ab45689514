#pragma once
// GrabCut (OpenCV, cv::grabCut with GC_INIT_WITH_MASK) on every slice of one axis of the
// space-time volume, and the consolidation of the three axes' labelings into one alpha per frame.
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "compute/segmentation/space_time_slices.h"

namespace headon::segmentation {

// A slice needs at least this many pixels of each class (sure or probable) for GrabCut to fit its
// two colour models (5 Gaussians each, initialised by k-means).
inline constexpr int k_min_class_samples = 20;

// Cuts one image (CV_8UC3) with its trimap (CV_8UC1, GC_* labels); returns 0/1 labels (CV_8U).
// Where GrabCut cannot or need not run — no probable pixel, or too few samples of a class — the
// labels are the trimap's own classes (probable foreground → 1), so `ran` tells which happened.
cv::Mat grabcut_image(const cv::Mat& colour, const cv::Mat& trimap, int iterations, bool* ran = nullptr);

struct AxisRun {
    std::vector<cv::Mat> labels;  // per frame, 0/1, the volume's size
    int slices = 0;               // slices of this axis
    int cut = 0;                  // slices GrabCut ran on (the rest kept their trimap)
};

// GrabCut on every slice of `axis`, the slices spread over OpenCV's worker threads; `progress`
// (done, total slices) is called from the calling thread between batches.
AxisRun grabcut_axis(const std::vector<cv::Mat>& colour, const std::vector<cv::Mat>& trimap, SliceAxis axis,
                     int iterations, const std::function<void(int, int)>& progress = {});

// The consolidated alpha of each frame (CV_8U): 255 × the mean of the labelings (0/1 each), rounded;
// with the three axes and radius 0 a pixel is 0, 85, 170 or 255 and the mask (alpha ≥ 128) is their
// majority vote.
// `radius` > 0: the mean is first averaged over a (2·radius+1)³ box in (t, y, x) (clamped at the
// volume's ends), so the alpha takes any value in 0…255.
std::vector<cv::Mat> consolidate(const std::vector<const std::vector<cv::Mat>*>& labelings, int radius = 0);

// alpha ≥ 128 → 255, else 0.
cv::Mat alpha_mask(const cv::Mat& alpha);

}  // namespace headon::segmentation
