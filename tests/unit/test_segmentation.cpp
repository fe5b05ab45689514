// The segmentation stage's CPU parts (compute/segmentation) on tiny hand-made inputs whose answer
// is known: the trimap, slice extraction and insertion, GrabCut on a clean two-colour image, the
// consolidation vote, and the IoU / flicker metrics.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "compute/segmentation/segmentation_metrics.h"
#include "compute/segmentation/space_time_grabcut.h"
#include "compute/segmentation/space_time_slices.h"
#include "compute/segmentation/trimap.h"

using namespace headon::segmentation;

namespace {

cv::Mat square_mask(int size, int x0, int y0, int side) {
    cv::Mat m = cv::Mat::zeros(size, size, CV_8U);
    m(cv::Rect(x0, y0, side, side)).setTo(255);
    return m;
}

// Frames whose pixel (y, x) of frame t holds the value 100·t + 10·y + x (3 frames of 2 × 4).
std::vector<cv::Mat> numbered_volume() {
    std::vector<cv::Mat> frames;
    for (int t = 0; t < 3; ++t) {
        cv::Mat f(2, 4, CV_16U);
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 4; ++x) f.at<uint16_t>(y, x) = uint16_t(100 * t + 10 * y + x);
        frames.push_back(f);
    }
    return frames;
}

}  // namespace

TEST(SegMetrics, IouOfHandMadeMasks) {
    const cv::Mat a = square_mask(10, 0, 0, 4);  // 16 pixels
    const cv::Mat b = square_mask(10, 2, 0, 4);  // 16 pixels, 8 shared
    EXPECT_DOUBLE_EQ(mask_iou(a, a), 1.0);
    EXPECT_DOUBLE_EQ(mask_iou(a, b), 8.0 / 24.0);
    EXPECT_DOUBLE_EQ(mask_iou(a, square_mask(10, 5, 5, 4)), 0.0);
    EXPECT_DOUBLE_EQ(mask_iou(cv::Mat::zeros(10, 10, CV_8U), cv::Mat::zeros(10, 10, CV_8U)), 1.0);
    EXPECT_DOUBLE_EQ(mean_iou({a, a}, {a, b}), (1.0 + 8.0 / 24.0) / 2.0);
}

TEST(SegMetrics, FlickerCountsOnlyChangesTheTruthDoesNotMake) {
    const cv::Mat truth = square_mask(10, 2, 2, 4);  // 16 pixels, still
    // The estimate gains 4 pixels in the second frame although the truth did not move: 4 spurious
    // changes over a mean estimated size of (16 + 20) / 2 = 18.
    cv::Mat grown = truth.clone();
    grown(cv::Rect(6, 2, 1, 4)).setTo(255);
    EXPECT_DOUBLE_EQ(flicker_pair(truth, grown, truth, truth), 4.0 / 18.0);
    // The truth moves one column right and the estimate follows exactly: no flicker.
    const cv::Mat moved = square_mask(10, 3, 2, 4);
    EXPECT_DOUBLE_EQ(flicker_pair(truth, moved, truth, moved), 0.0);
    // The truth moves, the estimate stays: its changes are none, so none are spurious either.
    EXPECT_DOUBLE_EQ(flicker_pair(truth, truth, truth, moved), 0.0);
    // Over a sequence: the mean over the pairs; both estimates empty → 0.
    const cv::Mat empty = cv::Mat::zeros(10, 10, CV_8U);
    EXPECT_DOUBLE_EQ(flicker({truth, grown, grown}, {truth, truth, truth}), (4.0 / 18.0 + 0.0) / 2.0);
    EXPECT_DOUBLE_EQ(flicker({empty, empty}, {truth, truth}), 0.0);
    EXPECT_DOUBLE_EQ(flicker({truth}, {truth}), 0.0);
}

TEST(SegSlices, ExtractAndInsertFollowTheAxes) {
    const std::vector<cv::Mat> v = numbered_volume();
    EXPECT_EQ(slice_count(v, SliceAxis::t), 3);
    EXPECT_EQ(slice_count(v, SliceAxis::x), 4);
    EXPECT_EQ(slice_count(v, SliceAxis::y), 2);
    // x-slice 2: rows y, columns t.
    const cv::Mat x = extract_slice(v, SliceAxis::x, 2);
    ASSERT_EQ(x.size(), cv::Size(3, 2));
    EXPECT_EQ(x.at<uint16_t>(1, 2), 212);  // y 1, t 2, x 2
    EXPECT_EQ(x.at<uint16_t>(0, 1), 102);
    // y-slice 1: rows t, columns x.
    const cv::Mat y = extract_slice(v, SliceAxis::y, 1);
    ASSERT_EQ(y.size(), cv::Size(4, 3));
    EXPECT_EQ(y.at<uint16_t>(2, 3), 213);  // t 2, y 1, x 3
    EXPECT_EQ(extract_slice(v, SliceAxis::t, 1).at<uint16_t>(1, 3), 113);
    // Inserting every slice of an axis into zeros rebuilds the volume.
    for (SliceAxis axis : {SliceAxis::t, SliceAxis::x, SliceAxis::y}) {
        std::vector<cv::Mat> rebuilt;
        for (const cv::Mat& f : v) rebuilt.push_back(cv::Mat::zeros(f.size(), f.type()));
        for (int i = 0; i < slice_count(v, axis); ++i) insert_slice(rebuilt, axis, i, extract_slice(v, axis, i));
        for (size_t t = 0; t < v.size(); ++t) EXPECT_EQ(cv::countNonZero(rebuilt[t] != v[t]), 0) << slice_axis_name(axis);
    }
}

TEST(SegTrimap, ErosionDilationAndEvidence) {
    SegmentationParams params;
    params.erode_px = 2;
    params.dilate_px = 3;
    const cv::Mat proxy = square_mask(40, 10, 10, 20);  // x, y in 10..29
    // Evidence: foreground only in the left half of the band; the band's right half looks like background.
    cv::Mat evidence = cv::Mat::zeros(40, 40, CV_8U);
    evidence(cv::Rect(0, 0, 20, 40)).setTo(255);
    const cv::Mat trimap = make_trimap(proxy, evidence, cv::Mat(), cv::Mat(), params);
    EXPECT_EQ(trimap.at<uchar>(20, 20), cv::GC_FGD);     // deep inside
    EXPECT_EQ(trimap.at<uchar>(0, 0), cv::GC_BGD);       // far outside
    EXPECT_EQ(trimap.at<uchar>(20, 8), cv::GC_PR_FGD);   // 2 px left of the proxy, evidence says foreground
    EXPECT_EQ(trimap.at<uchar>(20, 31), cv::GC_PR_BGD);  // 2 px right of it, evidence says background
    EXPECT_EQ(trimap.at<uchar>(20, 11), cv::GC_PR_FGD);  // inside the proxy but within the erosion
    EXPECT_EQ(trimap.at<uchar>(20, 6), cv::GC_BGD);      // 4 px out: beyond the dilation
    EXPECT_EQ(trimap.at<uchar>(20, 12), cv::GC_FGD);     // the erosion's first sure pixel
    // Depth at the background inside the eroded proxy: the proxy is too wide there → probable background.
    cv::Mat depth(40, 40, CV_32F, cv::Scalar(2.0f)), background(40, 40, CV_32F, cv::Scalar(2.0f));
    depth.at<float>(20, 20) = 2.02f;  // within the margin of the wall
    depth.at<float>(20, 21) = 0.0f;   // no sample: nothing known
    const cv::Mat with_depth = make_trimap(proxy, evidence, depth, background, params);
    EXPECT_EQ(with_depth.at<uchar>(20, 20), cv::GC_PR_BGD);
    EXPECT_EQ(with_depth.at<uchar>(20, 21), cv::GC_FGD);
}

TEST(SegTrimap, DepthDecidesWhereBothSamplesExistAndHsvElsewhere) {
    SegmentationParams params;
    params.cleanup_px = 0;
    // Background: a grey wall at 2 m. Frame: a red pixel, a grey pixel in front of the wall, a red
    // pixel whose depth says wall, a red pixel without depth.
    cv::Mat background_rgb(1, 4, CV_8UC3, cv::Scalar(120, 120, 120)), frame_rgb = background_rgb.clone();
    frame_rgb.at<cv::Vec3b>(0, 0) = {200, 30, 30};
    frame_rgb.at<cv::Vec3b>(0, 2) = {200, 30, 30};
    frame_rgb.at<cv::Vec3b>(0, 3) = {200, 30, 30};
    const cv::Mat background_depth(1, 4, CV_32F, cv::Scalar(2.0f));
    cv::Mat depth(1, 4, CV_32F, cv::Scalar(0.0f));
    depth.at<float>(0, 1) = 0.8f;  // grey but well in front: the actor
    depth.at<float>(0, 2) = 1.95f; // red but at the wall (within the 0.1 m margin)
    const cv::Mat evidence = foreground_evidence(hsv_cone(frame_rgb), depth, hsv_cone(background_rgb), background_depth, params);
    EXPECT_EQ(evidence.at<uchar>(0, 0), 255);  // colour differs, no depth
    EXPECT_EQ(evidence.at<uchar>(0, 1), 255);  // depth in front
    EXPECT_EQ(evidence.at<uchar>(0, 2), 0);    // depth at the wall wins over colour
    EXPECT_EQ(evidence.at<uchar>(0, 3), 255);
    // Without depth, HSV alone: the grey pixel matches the wall.
    const cv::Mat colour_only = foreground_evidence(hsv_cone(frame_rgb), cv::Mat(), hsv_cone(background_rgb), cv::Mat(), params);
    EXPECT_EQ(colour_only.at<uchar>(0, 1), 0);
    EXPECT_EQ(colour_only.at<uchar>(0, 2), 255);
}

TEST(SegTrimap, HsvConeIgnoresTheHueOfGreys) {
    // Two near-blacks of opposite hue are close in the cone; two saturated colours of opposite hue far.
    cv::Mat greys(1, 2, CV_8UC3), colours(1, 2, CV_8UC3);
    greys.at<cv::Vec3b>(0, 0) = {4, 2, 2};
    greys.at<cv::Vec3b>(0, 1) = {2, 4, 4};
    colours.at<cv::Vec3b>(0, 0) = {220, 20, 20};
    colours.at<cv::Vec3b>(0, 1) = {20, 220, 220};
    const cv::Mat g = hsv_cone(greys), c = hsv_cone(colours);
    EXPECT_LT(cv::norm(g.at<cv::Vec3f>(0, 0) - g.at<cv::Vec3f>(0, 1)), 0.03);
    EXPECT_GT(cv::norm(c.at<cv::Vec3f>(0, 0) - c.at<cv::Vec3f>(0, 1)), 1.0);
}

TEST(SegMedianBackground, PerPixelMedianOutvotesAPasserBy) {
    std::vector<cv::Mat> colour, depth;
    for (int i = 0; i < 5; ++i) {
        colour.push_back(cv::Mat(2, 2, CV_8UC3, cv::Scalar(100 + i, 50, 50)));
        depth.push_back(cv::Mat(2, 2, CV_32F, cv::Scalar(2.0f + 0.01f * float(i))));
    }
    colour[4].at<cv::Vec3b>(0, 0) = {255, 255, 255};  // someone walked by in one frame
    depth[0].at<float>(1, 1) = 0;                      // one hole: the median of the other four
    for (int i = 0; i < 3; ++i) depth[size_t(i)].at<float>(0, 1) = 0;  // mostly holes: no background depth
    const BackgroundModel m = median_background(colour, depth);
    EXPECT_EQ(m.colour.at<cv::Vec3b>(0, 0), cv::Vec3b(102, 50, 50));
    EXPECT_EQ(m.colour.at<cv::Vec3b>(1, 0), cv::Vec3b(102, 50, 50));
    EXPECT_NEAR(m.depth_m.at<float>(1, 1), 2.025f, 1e-6);
    EXPECT_EQ(m.depth_m.at<float>(0, 1), 0.0f);
    EXPECT_NEAR(m.depth_m.at<float>(0, 0), 2.02f, 1e-6);
}

TEST(SegGrabCut, FindsATwoColourSquareFromAGenerousTrimap) {
    // A red square on a blue field with noise; the trimap's band is 6 px wide on each side and its
    // probable labels are deliberately wrong on one side (probable foreground on blue pixels).
    cv::Mat image(60, 60, CV_8UC3, cv::Scalar(30, 40, 200));
    image(cv::Rect(20, 20, 20, 20)).setTo(cv::Scalar(200, 40, 30));
    cv::Mat noise(image.size(), CV_8UC3);
    cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(6));
    image += noise;
    cv::Mat trimap(60, 60, CV_8U, cv::Scalar(cv::GC_BGD));
    trimap(cv::Rect(14, 14, 32, 32)).setTo(cv::GC_PR_FGD);
    trimap(cv::Rect(26, 26, 8, 8)).setTo(cv::GC_FGD);
    bool ran = false;
    const cv::Mat labels = grabcut_image(image, trimap, 3, &ran);
    EXPECT_TRUE(ran);
    EXPECT_GT(mask_iou(labels, square_mask(60, 20, 20, 20)), 0.99);
    // No probable pixel: the trimap's own classes come back and GrabCut does not run.
    cv::Mat sure(60, 60, CV_8U, cv::Scalar(cv::GC_BGD));
    sure(cv::Rect(20, 20, 20, 20)).setTo(cv::GC_FGD);
    EXPECT_DOUBLE_EQ(mask_iou(grabcut_image(image, sure, 3, &ran), square_mask(60, 20, 20, 20)), 1.0);
    EXPECT_FALSE(ran);
}

TEST(SegConsolidate, UnionOfThreeLabelingsAndTheAlphaLevels) {
    const cv::Mat zero = cv::Mat::zeros(1, 5, CV_8U);
    cv::Mat t = zero.clone(), x = zero.clone(), y = zero.clone();
    t.at<uchar>(0, 1) = 1;                           // one vote, from the t-slice
    y.at<uchar>(0, 2) = 1;                           // one vote, from a y-slice
    t.at<uchar>(0, 3) = x.at<uchar>(0, 3) = 1;       // two votes
    t.at<uchar>(0, 4) = x.at<uchar>(0, 4) = y.at<uchar>(0, 4) = 1;  // three
    const std::vector<cv::Mat> ts{t}, xs{x}, ys{y};
    const std::vector<cv::Mat> alpha = consolidate({&ts, &xs, &ys});
    ASSERT_EQ(alpha.size(), 1u);
    EXPECT_EQ(alpha[0].at<uchar>(0, 0), 0);
    EXPECT_EQ(alpha[0].at<uchar>(0, 1), 128);
    EXPECT_EQ(alpha[0].at<uchar>(0, 2), 128);
    EXPECT_EQ(alpha[0].at<uchar>(0, 3), 192);  // 128 + 127 / 2, rounded
    EXPECT_EQ(alpha[0].at<uchar>(0, 4), 255);
    const cv::Mat mask = alpha_mask(alpha[0]);
    EXPECT_EQ(mask.at<uchar>(0, 0), 0);
    for (int c = 1; c < 5; ++c) EXPECT_EQ(mask.at<uchar>(0, c), 255) << c;
    // One labeling (per-frame GrabCut): its own labels, 0 or 255.
    const std::vector<cv::Mat> single = consolidate({&ys});
    EXPECT_EQ(single[0].at<uchar>(0, 1), 0);
    EXPECT_EQ(single[0].at<uchar>(0, 2), 255);
}
