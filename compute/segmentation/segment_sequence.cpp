#include "compute/segmentation/segment_sequence.h"

#include <chrono>
#include <string>

#include <opencv2/imgproc.hpp>

#include "compute/segmentation/proxy_masks.h"
#include "compute/segmentation/space_time_grabcut.h"

namespace headon::segmentation {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string size_text(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

Result<void> check_input(const SegmentationInput& in) {
    const cv::Size size(in.camera.width, in.camera.height);
    if (in.colour.empty()) return make_error("no frames to segment");
    if (!in.proxy) return make_error("no proxy mesh");
    if (in.camera_from_proxy.size() != in.colour.size())
        return make_error(std::to_string(in.camera_from_proxy.size()) + " poses for " + std::to_string(in.colour.size()) +
                          " frames");
    if (!in.depth_m.empty() && in.depth_m.size() != in.colour.size())
        return make_error(std::to_string(in.depth_m.size()) + " depth frames for " + std::to_string(in.colour.size()) +
                          " colour frames");
    for (size_t i = 0; i < in.colour.size(); ++i) {
        if (in.colour[i].size() != size || in.colour[i].type() != CV_8UC3)
            return make_error("frame " + std::to_string(i) + ": colour is " + size_text(in.colour[i].size()) +
                              " (8-bit RGB expected), the camera " + size_text(size));
        if (!in.depth_m.empty() && (in.depth_m[i].size() != size || in.depth_m[i].type() != CV_32F))
            return make_error("frame " + std::to_string(i) + ": depth is " + size_text(in.depth_m[i].size()) +
                              " (float metres expected), the colour " + size_text(size));
    }
    if (in.background.colour.size() != size || in.background.colour.type() != CV_8UC3)
        return make_error("the background is " + size_text(in.background.colour.size()) + ", the frames " + size_text(size));
    if (!in.background.depth_m.empty() && in.background.depth_m.size() != size)
        return make_error("the background depth is " + size_text(in.background.depth_m.size()) + ", the frames " +
                          size_text(size));
    return {};
}

}  // namespace

Result<SegmentationResult> segment_sequence(gpu::Context& context, graph::TransientPool& pool,
                                            const SegmentationInput& in, const SegmentationParams& params,
                                            const SegmentationProgress& progress) {
    if (auto ok = check_input(in); !ok) return ok.error();
    auto report = [&](const char* stage, size_t done, size_t total) {
        if (progress) progress(stage, done, total);
    };
    SegmentationResult result;
    const size_t n = in.colour.size();

    auto start = std::chrono::steady_clock::now();
    auto masks = render_proxy_masks(context, pool, *in.proxy, in.camera, in.camera_from_proxy,
                                    [&](size_t done, size_t total) { report("proxy", done, total); });
    if (!masks) return masks.error();
    result.initial = std::move(*masks);
    result.seconds.proxy = seconds_since(start);

    // Trimaps of whole frames (cheap), and the region of interest: every frame's dilated proxy.
    start = std::chrono::steady_clock::now();
    const bool with_depth = !in.depth_m.empty() && !in.background.depth_m.empty();
    const cv::Mat background_cone = hsv_cone(in.background.colour);
    std::vector<cv::Mat> trimaps(n);
    cv::Rect roi;
    for (size_t i = 0; i < n; ++i) {
        const cv::Mat depth = with_depth ? in.depth_m[i] : cv::Mat();
        const cv::Mat background_depth = with_depth ? in.background.depth_m : cv::Mat();
        const cv::Mat evidence = foreground_evidence(hsv_cone(in.colour[i]), depth, background_cone, background_depth, params);
        trimaps[i] = make_trimap(result.initial[i], evidence, depth, background_depth, params);
        const cv::Rect box = cv::boundingRect(trimaps[i] != cv::GC_BGD);
        roi = roi.empty() ? box : (box.empty() ? roi : (roi | box));
        report("trimap", i + 1, n);
    }
    if (roi.empty()) return make_error("the proxy covers no pixel of any frame (wrong poses or intrinsics?)");
    const cv::Rect frame_rect(0, 0, in.camera.width, in.camera.height);
    roi = cv::Rect(roi.x - params.roi_margin_px, roi.y - params.roi_margin_px, roi.width + 2 * params.roi_margin_px,
                   roi.height + 2 * params.roi_margin_px) & frame_rect;
    result.roi = roi;
    std::vector<cv::Mat> colour_roi(n), trimap_roi(n);
    for (size_t i = 0; i < n; ++i) {
        colour_roi[i] = in.colour[i](roi).clone();
        trimap_roi[i] = trimaps[i](roi).clone();
    }
    result.seconds.trimap = seconds_since(start);

    const SliceAxis axes[3] = {SliceAxis::t, SliceAxis::x, SliceAxis::y};
    double* stage_seconds[3] = {&result.seconds.grabcut_t, &result.seconds.grabcut_x, &result.seconds.grabcut_y};
    std::vector<cv::Mat> labels[3];
    const int axis_count = params.space_time ? 3 : 1;
    for (int a = 0; a < axis_count; ++a) {
        start = std::chrono::steady_clock::now();
        const std::string stage = std::string("grabcut ") + slice_axis_name(axes[a]);
        AxisRun run = grabcut_axis(colour_roi, trimap_roi, axes[a], params.grabcut_iterations,
                                   [&](int done, int total) { report(stage.c_str(), size_t(done), size_t(total)); });
        labels[a] = std::move(run.labels);
        result.slices_cut[a] = run.cut;
        *stage_seconds[a] = seconds_since(start);
    }

    start = std::chrono::steady_clock::now();
    std::vector<const std::vector<cv::Mat>*> votes;
    for (int a = 0; a < axis_count; ++a) votes.push_back(&labels[a]);
    const std::vector<cv::Mat> alpha_roi = consolidate(votes);
    for (size_t i = 0; i < n; ++i) {
        cv::Mat alpha = cv::Mat::zeros(frame_rect.size(), CV_8U), per_frame = cv::Mat::zeros(frame_rect.size(), CV_8U);
        alpha_roi[i].copyTo(alpha(roi));
        cv::Mat(labels[0][i] * 255).copyTo(per_frame(roi));
        result.alpha.push_back(alpha);
        result.per_frame.push_back(per_frame);
        result.trimap.push_back((trimaps[i] & 1) * 255);
        for (int a = 1; a < axis_count; ++a) {
            cv::Mat axis_mask = cv::Mat::zeros(frame_rect.size(), CV_8U);
            cv::Mat(labels[a][i] * 255).copyTo(axis_mask(roi));
            (a == 1 ? result.x_slices : result.y_slices).push_back(axis_mask);
        }
    }
    result.seconds.consolidate = seconds_since(start);
    return result;
}

}  // namespace headon::segmentation
