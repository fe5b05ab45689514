#include "compute/segmentation/trimap.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "engine/util/statistics.h"

namespace headon::segmentation {

cv::Mat disc(int radius) {
    return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
}

BackgroundModel median_background(const std::vector<cv::Mat>& colour, const std::vector<cv::Mat>& depth_m) {
    BackgroundModel model;
    if (colour.empty()) return model;
    const int rows = colour[0].rows, cols = colour[0].cols;
    model.colour.create(rows, cols, CV_8UC3);
    std::vector<double> values;
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x)
            for (int c = 0; c < 3; ++c) {
                values.clear();
                for (const cv::Mat& frame : colour) values.push_back(frame.at<cv::Vec3b>(y, x)[c]);
                model.colour.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<uchar>(median(values));
            }
    if (depth_m.empty()) return model;
    model.depth_m.create(rows, cols, CV_32F);
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x) {
            values.clear();
            for (const cv::Mat& frame : depth_m)
                if (const float d = frame.at<float>(y, x); d > 0) values.push_back(d);
            model.depth_m.at<float>(y, x) = 2 * values.size() >= depth_m.size() && !values.empty() ? float(median(values)) : 0.0f;
        }
    return model;
}

cv::Mat hsv_cone(const cv::Mat& rgb8) {
    cv::Mat unit, hsv;
    rgb8.convertTo(unit, CV_32FC3, 1.0 / 255.0);
    cv::cvtColor(unit, hsv, cv::COLOR_RGB2HSV);  // float input: H in degrees, S and V in [0, 1]
    cv::Mat cone(rgb8.size(), CV_32FC3);
    hsv.forEach<cv::Vec3f>([&](const cv::Vec3f& p, const int* at) {
        const float h = p[0] * float(CV_PI / 180.0), sv = p[1] * p[2];
        cone.at<cv::Vec3f>(at[0], at[1]) = cv::Vec3f(sv * std::cos(h), sv * std::sin(h), p[2]);
    });
    return cone;
}

cv::Mat foreground_evidence(const cv::Mat& frame_cone, const cv::Mat& depth_m, const cv::Mat& background_cone,
                            const cv::Mat& background_depth_m, const SegmentationParams& params) {
    cv::Mat difference;
    cv::absdiff(frame_cone, background_cone, difference);
    difference = difference.mul(difference);
    cv::Mat distance_sq;
    cv::transform(difference, distance_sq, cv::Matx13f(1, 1, 1));
    cv::Mat evidence = distance_sq > params.hsv_threshold * params.hsv_threshold;
    if (!depth_m.empty() && !background_depth_m.empty()) {
        const float margin = float(params.depth_margin_m);
        evidence.forEach<uchar>([&](uchar& e, const int* at) {
            const float d = depth_m.at<float>(at[0], at[1]), b = background_depth_m.at<float>(at[0], at[1]);
            if (d > 0 && b > 0) e = d < b - margin ? 255 : 0;
        });
    }
    if (params.cleanup_px > 0) {
        const cv::Mat element = disc(params.cleanup_px);
        cv::morphologyEx(evidence, evidence, cv::MORPH_OPEN, element);
        cv::morphologyEx(evidence, evidence, cv::MORPH_CLOSE, element);
    }
    return evidence;
}

cv::Mat make_trimap(const cv::Mat& proxy_mask, const cv::Mat& evidence, const cv::Mat& depth_m,
                    const cv::Mat& background_depth_m, const SegmentationParams& params) {
    const cv::Mat covered = proxy_mask != 0;
    cv::Mat sure, possible;
    cv::erode(covered, sure, disc(params.erode_px));
    cv::dilate(covered, possible, disc(params.dilate_px));
    const bool with_depth = !depth_m.empty() && !background_depth_m.empty();
    const float margin = float(params.depth_margin_m);
    cv::Mat trimap(proxy_mask.size(), CV_8U, cv::Scalar(cv::GC_BGD));
    trimap.forEach<uchar>([&](uchar& label, const int* at) {
        const int y = at[0], x = at[1];
        if (!possible.at<uchar>(y, x)) return;
        label = evidence.at<uchar>(y, x) ? cv::GC_PR_FGD : cv::GC_PR_BGD;
        if (!sure.at<uchar>(y, x)) return;
        label = cv::GC_FGD;
        if (with_depth) {
            const float d = depth_m.at<float>(y, x), b = background_depth_m.at<float>(y, x);
            if (d > 0 && b > 0 && d >= b - margin) label = cv::GC_PR_BGD;
        }
    });
    return trimap;
}

}  // namespace headon::segmentation
