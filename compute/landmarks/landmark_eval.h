#pragma once
// Measuring a LandmarkDetector: on a hand-labelled image (one search, the best-scoring face) and
// on a sequence with ground-truth `landmarks_2d` (the synthetic studio's), tracked or searched
// every frame. NME as in landmark_metrics.h, over all 68 points and over the 51 inner points
// 17–67 (iBUG's jaw points follow the visible contour, the studio's are fixed model vertices, so
// on turned faces the jaw differs by definition, not only by error).
#include <filesystem>
#include <optional>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "compute/landmarks/landmark_tracker.h"
#include "engine/io/sequence.h"
#include "engine/util/result.h"

namespace headon::landmarks {

struct ImageFit {
    int faces = 0;                           // how many the search found
    std::optional<FaceDetection> detection;  // the one fitted; nullopt: none (or none on the labelled face)
    LandmarkPoints points{};
    double detect_ms = 0, fit_ms = 0;
};
// One search, then a fit in the best-scoring detection — or, given the labelled face's box (the
// bounding box of its hand-placed points), in the detection that overlaps it most among those
// whose centre lies inside it: an image may show several people (breakingbad.jpg does), and the
// error of the face that was not labelled means nothing.
ImageFit fit_face(LandmarkDetector& detector, const GreyImage& image, const std::optional<FaceBox>& labelled = {});

struct FrameEvaluation {
    int frame = 0;
    bool found = false;
    FitSource source = FitSource::detected;
    LostReason lost = LostReason::none;  // why the previous track was given up this frame
    double nme_all = 0, nme_inner = 0;
    double px_all = 0, px_inner = 0;  // the same errors in pixels (mean_distance_px)
    double ms = 0;  // the tracker's time for the frame (grey conversion included)
    LandmarkPoints points{};  // when found
};

struct SequenceEvalOptions {
    int first = 0, last = -1;  // frames, inclusive; last < 0: to the end
    bool track = true;         // false: search every frame (the cost tracking saves)
    TrackerParams tracker;
};

struct SequenceEvaluation {
    std::vector<FrameEvaluation> frames;
    TrackerStats stats;
    int missed = 0;  // frames without a face
    double mean_nme_all = 0, mean_nme_inner = 0;  // over frames with a face
    double median_detected_ms = 0, median_tracked_ms = 0;  // 0 when there were none
};

// Errors: a frame range outside the sequence, no ground truth, a frame without a valid
// `landmarks_2d` (68 [x, y] pairs), an unreadable colour image (named by the reader).
Result<SequenceEvaluation> evaluate_sequence(LandmarkDetector& detector, const io::Sequence& sequence,
                                             const SequenceEvalOptions& options);

// 68 [x, y] pairs (the studio's `landmarks_2d`); `where` names the source in the error.
Result<LandmarkPoints> landmarks_from_json(const nlohmann::json& value, const std::string& where);

}  // namespace headon::landmarks
