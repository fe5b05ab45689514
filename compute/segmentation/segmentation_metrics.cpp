#include "compute/segmentation/segmentation_metrics.h"

#include <algorithm>

namespace headon::segmentation {

double mask_iou(const cv::Mat& estimate, const cv::Mat& truth) {
    const cv::Mat e = estimate != 0, t = truth != 0;
    const int intersection = cv::countNonZero(e & t), united = cv::countNonZero(e | t);
    return united == 0 ? 1.0 : double(intersection) / double(united);
}

double mean_iou(const std::vector<cv::Mat>& estimate, const std::vector<cv::Mat>& truth) {
    const size_t n = std::min(estimate.size(), truth.size());
    if (n == 0) return 0.0;
    double sum = 0;
    for (size_t i = 0; i < n; ++i) sum += mask_iou(estimate[i], truth[i]);
    return sum / double(n);
}

double flicker_pair(const cv::Mat& estimate_a, const cv::Mat& estimate_b, const cv::Mat& truth_a, const cv::Mat& truth_b) {
    const cv::Mat ea = estimate_a != 0, eb = estimate_b != 0;
    const cv::Mat estimate_changed = ea ^ eb, truth_changed = (truth_a != 0) ^ (truth_b != 0);
    const int spurious = cv::countNonZero(estimate_changed & ~truth_changed);
    const double size = 0.5 * double(cv::countNonZero(ea) + cv::countNonZero(eb));
    return size == 0 ? 0.0 : double(spurious) / size;
}

double flicker(const std::vector<cv::Mat>& estimate, const std::vector<cv::Mat>& truth) {
    const size_t n = std::min(estimate.size(), truth.size());
    if (n < 2) return 0.0;
    double sum = 0;
    for (size_t i = 0; i + 1 < n; ++i) sum += flicker_pair(estimate[i], estimate[i + 1], truth[i], truth[i + 1]);
    return sum / double(n - 1);
}

}  // namespace headon::segmentation
