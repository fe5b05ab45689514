#pragma once
// Space-time foreground segmentation of a calibration sequence (paper §5.1): the one entry point
// `headon segment` and `headon calibrate` call.
//   1. proxy     the proxy mesh re-projected into every frame (proxy_masks.h)
//   2. trimap    erosion / dilation into sure and probable classes, HSV (and depth) background
//                subtraction in the band between them (trimap.h)
//   3. grabcut   OpenCV GrabCut on the t-, x- and y-slices of the space-time volume inside one region
//                of interest around the projected proxy (space_time_grabcut.h)
//   4. consolidate  the three labelings into one alpha per frame, the mask their union (space_time_grabcut.h says why)
// The t-slice labels are per-frame GrabCut, returned too as the comparison.
#include <functional>
#include <memory>
#include <vector>

#include <glm/ext/matrix_double4x4.hpp>
#include <opencv2/core.hpp>

#include "compute/segmentation/segmentation_params.h"
#include "compute/segmentation/trimap.h"
#include "engine/graph/frame_graph.h"
#include "engine/io/mesh_file.h"
#include "engine/util/camera.h"
#include "engine/util/result.h"

namespace headon::segmentation {

struct SegmentationInput {
    Intrinsics camera;                          // the colour camera; every image is its size
    std::vector<cv::Mat> colour;                // CV_8UC3 RGB, one per frame
    std::vector<cv::Mat> depth_m;               // CV_32F metres registered to colour, 0 invalid; empty: no depth
    std::vector<glm::dmat4> camera_from_proxy;  // per frame: proxy coordinates → colour camera
    std::shared_ptr<const io::TriangleMesh> proxy;  // in the first camera's frame (reconstruct's output)
    BackgroundModel background;                 // depth_m empty when the sequence has none
};

struct StageSeconds {
    double proxy = 0, trimap = 0, grabcut_t = 0, grabcut_x = 0, grabcut_y = 0, consolidate = 0;
    double total() const { return proxy + trimap + grabcut_t + grabcut_x + grabcut_y + consolidate; }
};

struct SegmentationResult {
    std::vector<cv::Mat> alpha;      // CV_8U per frame, full size: the consolidation (mask = alpha ≥ 128)
    std::vector<cv::Mat> per_frame;  // CV_8U 0/255: GrabCut on each frame alone (the t-slices)
    std::vector<cv::Mat> initial;    // CV_8U 0/255: the proxy's coverage
    std::vector<cv::Mat> trimap;     // CV_8U 0/255: the trimap's foreground (sure + probable), before GrabCut
    std::vector<cv::Mat> x_slices, y_slices;  // CV_8U 0/255: each axis's labels alone (empty: per-frame run)
    cv::Rect roi;                    // where the slices were cut; outside it alpha is 0
    int slices_cut[3] = {0, 0, 0};   // t, x, y: slices GrabCut ran on
    StageSeconds seconds;
};

// (stage, done, total) from the calling thread: "proxy" per frame batch, "trimap" per frame,
// "grabcut t|x|y" per batch of slices.
using SegmentationProgress = std::function<void(const char* stage, size_t done, size_t total)>;

// Errors: no frames, frame counts or sizes that disagree, a background of another size, no proxy,
// a proxy that covers no pixel of any frame, the raster pass failing.
Result<SegmentationResult> segment_sequence(gpu::Context& context, graph::TransientPool& pool,
                                            const SegmentationInput& input, const SegmentationParams& params,
                                            const SegmentationProgress& progress = {});

}  // namespace headon::segmentation
