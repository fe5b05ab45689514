#include "compute/segmentation/space_time_grabcut.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace headon::segmentation {

cv::Mat grabcut_image(const cv::Mat& colour, const cv::Mat& trimap, int iterations, bool* ran) {
    int counts[4] = {0, 0, 0, 0};
    for (int y = 0; y < trimap.rows; ++y) {
        const uchar* row = trimap.ptr<uchar>(y);
        for (int x = 0; x < trimap.cols; ++x) ++counts[row[x] & 3];
    }
    const int background = counts[cv::GC_BGD] + counts[cv::GC_PR_BGD];
    const int foreground = counts[cv::GC_FGD] + counts[cv::GC_PR_FGD];
    const int probable = counts[cv::GC_PR_BGD] + counts[cv::GC_PR_FGD];
    cv::Mat labels = trimap.clone();
    const bool run = probable > 0 && background >= k_min_class_samples && foreground >= k_min_class_samples;
    if (run) {
        cv::Mat background_model, foreground_model;
        cv::grabCut(colour, labels, cv::Rect(), background_model, foreground_model, iterations, cv::GC_INIT_WITH_MASK);
    }
    if (ran) *ran = run;
    return labels & 1;  // GC_FGD (1) and GC_PR_FGD (3) are odd, the background classes even
}

AxisRun grabcut_axis(const std::vector<cv::Mat>& colour, const std::vector<cv::Mat>& trimap, SliceAxis axis,
                     int iterations, const std::function<void(int, int)>& progress) {
    AxisRun run;
    run.slices = slice_count(colour, axis);
    for (const cv::Mat& t : trimap) run.labels.push_back(cv::Mat::zeros(t.size(), CV_8U));
    std::vector<uchar> cut(size_t(run.slices), 0);
    // Batches of a few times the thread count keep the workers busy and the progress line moving.
    const int batch = std::max(8, 4 * cv::getNumThreads());
    for (int begin = 0; begin < run.slices; begin += batch) {
        const int end = std::min(run.slices, begin + batch);
        cv::parallel_for_(cv::Range(begin, end), [&](const cv::Range& range) {
            for (int i = range.start; i < range.end; ++i) {
                bool ran = false;
                const cv::Mat labels = grabcut_image(extract_slice(colour, axis, i), extract_slice(trimap, axis, i),
                                                     iterations, &ran);
                insert_slice(run.labels, axis, i, labels);
                cut[size_t(i)] = ran;
            }
        });
        if (progress) progress(end, run.slices);
    }
    run.cut = int(std::count(cut.begin(), cut.end(), uchar(1)));
    return run;
}

std::vector<cv::Mat> consolidate(const std::vector<const std::vector<cv::Mat>*>& labelings) {
    std::vector<cv::Mat> alpha;
    if (labelings.empty()) return alpha;
    const size_t frames = labelings[0]->size();
    const int m = int(labelings.size());
    // alpha by the count of foreground votes k = 0 … m.
    cv::Mat level(1, 256, CV_8U, cv::Scalar(255));
    level.at<uchar>(0) = 0;
    for (int k = 1; k <= m && m > 1; ++k) level.at<uchar>(k) = cv::saturate_cast<uchar>(128.0 + 127.0 * (k - 1) / (m - 1));
    for (size_t t = 0; t < frames; ++t) {
        cv::Mat votes = cv::Mat::zeros((*labelings[0])[t].size(), CV_8U);
        for (const auto* labels : labelings) votes += (*labels)[t];
        cv::Mat out;
        cv::LUT(votes, level, out);
        alpha.push_back(out);
    }
    return alpha;
}

cv::Mat alpha_mask(const cv::Mat& alpha) { return alpha >= 128; }

}  // namespace headon::segmentation
