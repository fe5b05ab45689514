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

// The consolidated alpha of each frame (CV_8U) from m labelings (0/1 each) of the same pixels:
// 0 where none says foreground, else 128 + 127 · (k − 1) / (m − 1) rounded, k of them saying so
// (255 when m = 1). The mask (alpha ≥ 128) is their union; the level says how many agree.
// Why the union and not the majority: the errors that survive each slice's cut are one-sided —
// actor pixels left background (measured on seeds 1, 2, 5: 6,004 / 706 / 251 missed against 3 / 6 / 0
// extra pixels for per-frame GrabCut). A band pixel of the wall's colour is pulled to background by
// the colour models whatever the trimap said, so a false "differs from the empty scene" is undone;
// an actor pixel in a colour of the wall (camouflage, where depth drops out at grazing angles) is
// pulled the same way, and only its context can keep it foreground. That context is what the
// three slices do not share (the frame's 2-D neighbourhood, one column over time, one row over
// time), so their misses fall on different pixels and the union keeps what any of them recovers
// (docs/accuracy.md, "Segmentation"). Sure labels are the same in every labeling (GrabCut keeps
// them), so only the band is decided here. Where the scene itself changes (a shadow on the wall)
// a slice's false foreground would be kept too: not measured, the studio has none.
std::vector<cv::Mat> consolidate(const std::vector<const std::vector<cv::Mat>*>& labelings);

// alpha ≥ 128 → 255, else 0.
cv::Mat alpha_mask(const cv::Mat& alpha);

}  // namespace headon::segmentation
