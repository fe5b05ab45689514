#pragma once
// Files around the segmentation: reading its inputs from folders (a body-calibration sequence, the
// proxy of `headon reconstruct` with its <stem>.poses.txt, a background recording, the synthetic
// studio's true masks) and writing its result (a mask folder, written atomically, and a picture).
//
// Mask folder (docs/formats.md, "Segmentation masks"):
//   DIR/NNNNNN.png        8-bit alpha of sequence frame NNNNNN (0 background … 255 foreground)
//   DIR/segmentation.json written last: frames, files, region of interest, seconds per stage
// It is written into a hidden sibling `.DIR.partial-<pid>` and renamed into place, so DIR is never
// half written; --overwrite replaces only a folder holding segmentation.json (or an empty one).
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "compute/segmentation/segment_sequence.h"
#include "engine/io/mesh_file.h"
#include "engine/io/tum_trajectory.h"
#include "engine/util/result.h"

namespace headon::segmentation {

struct LoadedSegmentationInput {
    SegmentationInput input;
    std::vector<int> frame_indices;  // the sequence's frame index of each input frame
    std::vector<cv::Mat> truth;      // the true foreground masks (with_groundtruth), CV_8U
    bool depth_used = false;         // depth registered to colour (identity depth_to_color, same camera)
    std::string depth_note;          // why depth is not used, when it is not
};

struct SegmentationSources {
    std::filesystem::path sequence, proxy, background;
    // Or the proxy and its poses in memory (`headon calibrate` has just fused them): `proxy` is not read.
    std::shared_ptr<const io::TriangleMesh> proxy_mesh;
    std::vector<io::TumPose> proxy_poses;
    int first = -1, last = -1;       // frame indices; -1: from the start / to the end
    bool with_groundtruth = false;
};

// The proxy's poses are read from <proxy stem>.poses.txt and matched to the frames by timestamp
// (within 0.5 ms). Errors name the file: a missing folder or file, a sequence without colour or
// colour intrinsics, a frame with no pose, a background of another size than the frames, a
// truncated or corrupt frame, a true mask missing or of another size (with_groundtruth).
Result<LoadedSegmentationInput> load_segmentation_input(const SegmentationSources& sources);

// `alpha` per frame named by `frame_indices`; `summary` goes into segmentation.json (frames and
// files are added). `overwrite`: replace an earlier mask folder.
Result<void> write_mask_folder(const std::filesystem::path& dir, const std::vector<cv::Mat>& alpha,
                               const std::vector<int>& frame_indices, nlohmann::json summary, bool overwrite);

// Up to `count` frames spread over the sequence, side by side at half size, each with the mask's
// outline (alpha ≥ 128) in green and the proxy's in red; written atomically as a PNG.
Result<void> write_segmentation_picture(const std::filesystem::path& path, const std::vector<cv::Mat>& colour,
                                        const std::vector<cv::Mat>& alpha, const std::vector<cv::Mat>& initial,
                                        int count = 4);

}  // namespace headon::segmentation
