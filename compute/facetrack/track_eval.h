#pragma once
// The face tracker against the synthetic studio's ground truth (issue 11 item 5): per frame the
// head pose (head_pose.head_to_camera: the face model's frame, so the tracked model_to_camera is
// compared directly, no alignment), the 53 expression weights, and the tracked model's 68 landmark
// vertices projected into the image against the truth's landmarks_2d (where landmarks_visible).
#include <array>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "compute/face/face_model.h"
#include "compute/facetrack/face_tracker.h"
#include "compute/facetrack/source_tracker.h"
#include "engine/io/sequence.h"
#include "engine/util/camera.h"

namespace headon::facetrack {

struct FaceTruth {
    int64_t timestamp_us = 0;
    glm::dmat4 head_to_camera{1.0};
    std::vector<double> expression;
    landmarks::LandmarkPoints landmarks_2d{};
    std::array<bool, 68> landmark_visible{};
    std::optional<glm::dmat4> torso_to_camera;  // torso_pose.torso_to_camera, when the truth has it
    std::optional<gaze::GazeAngles> gaze;       // gaze yaw/pitch relative to the head, when it has them
    bool eyes_closed = false;                   // gaze.closed
};

// Errors name the sequence and the frame: no ground truth, a frame without head_pose.head_to_camera
// (in the depth camera), an expression of another length than `expression_count`, malformed landmarks.
Result<std::vector<FaceTruth>> read_face_truth(const io::Sequence& sequence, size_t expression_count);

struct FaceFrameError {
    bool tracked = false;
    double rotation_deg = 0, translation_mm = 0, expression_mae = 0, landmark_px = 0;
};

struct FaceTrackEvaluation {
    std::vector<FaceFrameError> frames;
    size_t lost_frames = 0;
    // Over the tracked frames:
    double head_rot_median_deg = 0, head_trans_median_mm = 0;
    double expr_mae = 0;           // mean over frames of the mean |Δ| over the weights
    double landmark_px_mean = 0;   // mean over frames and visible landmarks
    double head_rot_max_deg = 0, head_trans_max_mm = 0;
    // The expression error split by whether the truth's weight is active (> 0.05): the mean hides
    // missed expressions behind the many weights that are 0 in most frames.
    double expr_mae_active = 0, expr_mae_inactive = 0;
};

FaceTrackEvaluation evaluate_face_tracking(const face::FaceModel& model, const Intrinsics& camera,
                                           const std::vector<FaceTruth>& truth, const std::vector<TrackedFace>& tracked);

// Torso, gaze and blinks of the whole source tracker (source_tracker.h) beside the face's figures:
//   torso: the tracked motion and the true one both relative to the first tracked torso frame s,
//          err_k = ∠(T̂_k T̂_s⁻¹, T_k T_s⁻¹) (as `headon eval torso`);
//   gaze:  the angle between the estimated and the true gaze direction over the frames whose truth
//          has open eyes in a fixation (the true gaze moving under 30°/s to both neighbours, as
//          `headon eval gaze`), where the estimate is valid; blinks: F1 of the estimate's closed
//          against the truth's gaze.closed over the frames with a gaze estimate.
struct SourceTrackEvaluation {
    FaceTrackEvaluation face;
    size_t torso_frames = 0;  // with a tracked torso pose
    double torso_rot_median_deg = 0, torso_rot_max_deg = 0;
    size_t gaze_scored = 0;
    double gaze_median_deg = 0;
    double blink_f1 = 0;
    int blink_true_positive = 0, blink_false_positive = 0, blink_false_negative = 0;
};
SourceTrackEvaluation evaluate_source_tracking(const face::FaceModel& model, const Intrinsics& camera,
                                               const std::vector<FaceTruth>& truth, const std::vector<SourceFrame>& frames);

// Without ground truth (real video): the tracked model's 68 projected landmarks against the
// detector's, and the frame-to-frame jitter on still stretches. A frame is still when it and the
// previous one are tracked with landmarks and the detector's landmarks 17–67 moved by a median of
// at most `still_px` between them (the median: dlib's own per-point jitter is ~0.5 px); jitter is
// the mean over those frames of the mean displacement of the 68 projected model landmarks, beside
// the detector's own on the same frames.
struct DetectorAgreement {
    size_t frames = 0;                // tracked frames with landmarks
    double landmark_px_mean = 0;      // mean over them and the 68 landmarks
    double landmark_px_mean_fixed = 0;  // the same over 17–67 (the jaw follows the silhouette)
    size_t still_frames = 0;
    double jitter_px = 0, detector_jitter_px = 0;
};
DetectorAgreement evaluate_against_detector(const face::FaceModel& model, const Intrinsics& camera,
                                            const std::vector<std::optional<landmarks::LandmarkPoints>>& detected,
                                            const std::vector<TrackedFace>& tracked, double still_px = 1.0);

// The tracked model's 68 landmark vertices, posed, projected into `camera` (pixel centres at +0.5).
landmarks::LandmarkPoints project_model_landmarks(const face::FaceModel& model, const TrackedFace& face,
                                                  const Intrinsics& camera);

}  // namespace headon::facetrack
