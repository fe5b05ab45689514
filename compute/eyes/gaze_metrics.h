#pragma once
// How the gaze classes and the head poses of an eye calibration compare with a synthetic actor's
// ground truth (the studio's groundtruth.json: `gaze.class`, `gaze.closed`, `head_pose`).
#include <cstddef>
#include <optional>
#include <vector>

#include <glm/ext/matrix_double4x4.hpp>

namespace headon::eyes {

// One frame's truth: `fixation` is the target fixated (absent in a saccade), `closed` both eyes
// more than half closed.
struct GazeTruth {
    std::optional<int> fixation;
    bool closed = false;
};

struct GazeScore {
    // Scored frames: those the truth labels as a fixation or closed. A saccade frame (no class,
    // open) is not scored, whatever it was labelled. A scored frame labelled "transition" counts
    // as wrong: it stays in the denominator.
    size_t scored = 0, correct = 0;
    size_t unlabelled = 0;          // frames labelled "transition", over the whole sequence
    size_t unlabelled_scored = 0;   // of them, frames the truth scores (counted wrong)
    size_t closed_truth = 0, closed_found = 0, closed_correct = 0;
    double accuracy() const { return scored ? double(correct) / double(scored) : 0.0; }
};

// `labels`: 0..fixations−1, `fixations` for closed, negative for a transition (gaze_segmentation.h).
// Sizes must match (std::invalid_argument otherwise).
GazeScore score_gaze(const std::vector<int>& labels, const std::vector<GazeTruth>& truth, int fixations);

struct PoseErrors {
    std::vector<double> rotation_deg, translation_mm;  // per frame
};

// Per frame, the estimated proxy → camera transform against the true one: the rotation angle of
// estimated · true⁻¹ and the distance between where each puts `point` (a point in the proxy frame,
// e.g. the head-frame origin), in mm.
PoseErrors pose_errors(const std::vector<glm::dmat4>& estimated, const std::vector<glm::dmat4>& truth,
                       const glm::dvec3& point);

}  // namespace headon::eyes
