#pragma once
// `headon eval gaze`: the gaze estimator over a sequence against the studio's ground truth
// (docs/synthetic.md: gaze yaw/pitch relative to the head, gaze.closed, eye_closure, pupils_2d,
// landmarks_2d, head_pose), or, without truth (a real video), what it found.
//
// Scored frames for gaze: the truth's eyes open (not gaze.closed) and in a fixation — the true gaze
// moves less than `fixation_deg_per_s` (30°/s, the usual velocity-threshold saccade rule) to both
// neighbouring frames; frames without a face or without a pupil in either eye are counted apart.
// Blinks: per frame, the estimate's closed against gaze.closed, as F1 over all frames with a face.
#include <optional>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "compute/gaze/gaze_estimator.h"
#include "compute/landmarks/landmark_detector.h"
#include "engine/io/sequence.h"

namespace headon::gaze {

struct GazeEvalOptions {
    landmarks::LandmarkDetector* detector = nullptr;  // null: the truth's landmarks_2d
    bool head_from_truth = true;                      // the truth's head_to_camera, else a frontal head
    std::optional<GazeClasses> classes;
    GazeParams params;
    double fixation_deg_per_s = 30;
};

struct GazeFrame {
    int frame = 0;
    bool face = false;
    GazeEstimate estimate;
    landmarks::LandmarkPoints points{};  // the landmarks used, when face
    bool has_truth = false, truth_closed = false, fixation = false;
    GazeAngles truth;
    std::optional<int> truth_class;
    double error_deg = -1;         // scored frames only
    double pupil_px[2] = {-1, -1}; // per eye, where the truth has it open and a pupil was found
};

struct GazeEvaluation {
    std::vector<GazeFrame> frames;
    int scored = 0, no_face = 0, no_pupil = 0;
    double gaze_median_deg = 0, gaze_yaw_median_deg = 0, gaze_pitch_median_deg = 0, gaze_mean_deg = 0;
    double blink_f1 = 0;
    BinaryScore blinks;
    double pupil_px_mean = 0;
    double ms_per_frame = 0, gpu_ms_per_frame = 0, landmark_ms_per_frame = 0;
    double ms_per_frame_median = 0;  // the mean is at the mercy of a shared machine's stalls
    std::optional<double> class_accuracy;  // with classes and a truth that has them (eye calibration)
    bool has_truth = false;
};

// Errors: an unreadable frame (named by the reader), a frame whose truth lacks a field the options
// need (named), a sequence without colour.
Result<GazeEvaluation> evaluate_gaze(gpu::Context& context, const io::Sequence& sequence, const GazeEvalOptions& options);

nlohmann::json gaze_evaluation_json(const GazeEvaluation& evaluation, bool per_frame);

}  // namespace headon::gaze
