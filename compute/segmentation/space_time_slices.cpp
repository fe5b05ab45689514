#include "compute/segmentation/space_time_slices.h"

namespace headon::segmentation {

const char* slice_axis_name(SliceAxis axis) {
    switch (axis) {
        case SliceAxis::t: return "t";
        case SliceAxis::x: return "x";
        case SliceAxis::y: return "y";
    }
    return "?";
}

int slice_count(const std::vector<cv::Mat>& frames, SliceAxis axis) {
    if (frames.empty()) return 0;
    switch (axis) {
        case SliceAxis::t: return int(frames.size());
        case SliceAxis::x: return frames[0].cols;
        case SliceAxis::y: return frames[0].rows;
    }
    return 0;
}

cv::Mat extract_slice(const std::vector<cv::Mat>& frames, SliceAxis axis, int index) {
    const int t_count = int(frames.size());
    if (axis == SliceAxis::t) return frames[size_t(index)].clone();
    const cv::Mat& first = frames[0];
    if (axis == SliceAxis::x) {
        cv::Mat slice(first.rows, t_count, first.type());
        for (int t = 0; t < t_count; ++t) frames[size_t(t)].col(index).copyTo(slice.col(t));
        return slice;
    }
    cv::Mat slice(t_count, first.cols, first.type());
    for (int t = 0; t < t_count; ++t) frames[size_t(t)].row(index).copyTo(slice.row(t));
    return slice;
}

void insert_slice(std::vector<cv::Mat>& frames, SliceAxis axis, int index, const cv::Mat& slice) {
    const int t_count = int(frames.size());
    if (axis == SliceAxis::t) {
        slice.copyTo(frames[size_t(index)]);
        return;
    }
    for (int t = 0; t < t_count; ++t) {
        cv::Mat target = axis == SliceAxis::x ? frames[size_t(t)].col(index) : frames[size_t(t)].row(index);
        (axis == SliceAxis::x ? slice.col(t) : slice.row(t)).copyTo(target);
    }
}

}  // namespace headon::segmentation
