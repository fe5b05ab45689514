#pragma once
// The space-time volume of a sequence (frames × rows × columns of one region of interest) and its
// three families of slices (paper §5.1, Fig. 6):
//   t-slice i: frame i itself (rows × columns);
//   x-slice c: column c of every frame, an image of rows × frames (pixel (y, t));
//   y-slice r: row r of every frame, an image of frames × columns (pixel (t, x)).
// GrabCut on an x- or y-slice connects a pixel to the same pixel one frame earlier and later, so
// its cut is smooth in time as well as along the slice's spatial axis.
#include <vector>

#include <opencv2/core.hpp>

namespace headon::segmentation {

enum class SliceAxis { t, x, y };
const char* slice_axis_name(SliceAxis axis);  // "t", "x", "y"

// Frames of one size and type (any OpenCV element type).
int slice_count(const std::vector<cv::Mat>& frames, SliceAxis axis);
cv::Mat extract_slice(const std::vector<cv::Mat>& frames, SliceAxis axis, int index);
// Writes `slice` (as extract_slice shaped it) back into the frames; slices of one axis touch
// disjoint pixels, so they may be inserted from several threads at once.
void insert_slice(std::vector<cv::Mat>& frames, SliceAxis axis, int index, const cv::Mat& slice);

}  // namespace headon::segmentation
