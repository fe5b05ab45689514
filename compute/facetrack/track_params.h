#pragma once
// Parameters of the per-frame face tracker (face_tracker.h). Energies are in the face fit's units
// (compute/facefit/facefit_params.h): (residual / 1 mm)², the dense term normalised to weigh 1000
// per mm² of RMS residual whatever the number of constraints.
#include <vector>

#include "compute/depth/depth_params.h"

namespace headon::facetrack {

// One Levenberg–Marquardt run with fixed correspondence rules on one depth pyramid level.
struct TrackStage {
    int level = 0;                    // depth pyramid level searched (0 = full resolution)
    int iterations = 4;
    float max_distance_m = 0.01f;     // projective matches farther away are pruned
    float max_normal_angle_deg = 45;  // model and frame normals further apart are pruned
    // Point-to-plane dominates: a projective match is the frame's point on the vertex's ray, not its
    // nearest, so a strong point-to-point pull drags the face along the surface toward the camera's
    // rays (at weight 1 the head rotation erred by 2.1–2.4° on actors 1 and 2, at 0.1 by 0.4–0.5°).
    float point_weight = 0.1f;        // per dense constraint, per mm² (point-to-point)
    float plane_weight = 1.0f;        // per dense constraint, per mm² (point-to-plane)
    float landmark_weight = 0.0f;     // per lifted landmark, per mm²
    float robust_scale_m = 0.003f;    // Cauchy scale of the dense matches
    float prior_scale = 1.0f;         // the regulariser's weights × this during the stage
    // RGB-only stages (FaceTrackParams::rgb_only): the 2-D landmark term's weight per landmark, per
    // px² of reprojection error (glsl/facetrack/landmarks_2d.comp). The depth fields above are unused.
    float landmark_px_weight = 0.0f;
    // RGB-only stages: the dense photometric term's weight, energy per (1 % intensity)² of RMS
    // residual over its constraints (photometric_model.h; 0: off).
    float photometric_weight = 0.0f;
};

struct FaceTrackParams {
    // A frame: coarse (half resolution, far-reaching matches) then fine. The previous frame's
    // parameters are the start: at 30 fps a head moves a few millimetres and degrees between frames,
    // inside the coarse stage's reach. dlib's landmarks steer only the starts: their points sit 3–5 mm
    // from the model's landmark vertices (their annotation convention), and with them on in the
    // coarse stage the head sat 0.7–0.8 mm off against 0.3–0.4 without (actors 1, 2, 25 frames).
    std::vector<TrackStage> stages = {
        {.level = 1, .iterations = 4, .max_distance_m = 0.02f, .max_normal_angle_deg = 60},
        {.level = 0, .iterations = 4, .max_distance_m = 0.008f, .max_normal_angle_deg = 45},
    };
    // The first frame (and a restart after a loss) starts from the mean face rigidly aligned to the
    // lifted landmarks, centimetres away: the face fit's schedule, the identity held near the mean
    // while the pose settles (prior × 100), then relaxed.
    std::vector<TrackStage> start_stages = {
        {.level = 1, .iterations = 8, .max_distance_m = 0.03f, .max_normal_angle_deg = 60, .landmark_weight = 0.5f,
         .prior_scale = 100.0f},
        {.level = 0, .iterations = 6, .max_distance_m = 0.015f, .max_normal_angle_deg = 50, .landmark_weight = 0.2f,
         .prior_scale = 10.0f},
        {.level = 0, .iterations = 6, .max_distance_m = 0.008f, .max_normal_angle_deg = 45},
    };
    // The identity is estimated over the first frames (free in the solve, under its statistical
    // prior, each frame starting from the last one's estimate), then fixed.
    int identity_frames = 10;
    float identity_weight = 1.0f;    // E_reg = identity_weight Σα² + expression_weight Σδ²
    // While the identity is estimated the expressions are held near neutral, as the face fit holds
    // them (compute/facefit/facefit_params.h): free together, the 53 blendshapes absorb the identity's
    // error and keep it once the identity is fixed (actor 1: cheekSquint_R at 0.9 for a truth of 0.08).
    float identity_expression_weight = 500.0f;
    // Weak against the dense term (1000 per mm² of RMS residual): a weight of 0.1 costs 1. At 2 the
    // weights the face does not use crept up frame after frame (mean |error| of the inactive ones
    // 0.17 after 10 frames of actor 1); 20 halved the expression error (0.196 → 0.104), 100 (with the
    // identity phase below) halved it again over 30 frames (0.131 → 0.060, dlib landmarks).
    float expression_weight = 100.0f;
    float lambda_initial = 1e-3f;
    float min_facing_cos = 0.1f;     // model vertices turned further from the camera are not matched
    int dense_stride = 3;            // every dense_stride-th vertex of the face model's fitting set
    float forehead_limit_m = 0.015f; // … up to this far above the brows (hair covers the rest)
    // Lost: fewer than this fraction of the dense constraints found the frame after the last
    // iteration (the face left the frame, was covered, or the solve ran away); the next frame
    // restarts from the landmarks.
    float min_kept_fraction = 0.25f;
    // The bilateral filter's smoothing keeps more matches under the normal-angle rule (1401 against
    // 1159 of 2406 on actor 1): the sensor's quantised depth makes central-difference normals noisy.
    depth::DepthParams depth{.levels = 2};

    // RGB-only mode (ordinary webcams, no depth): the depth terms are off; the 68 landmarks are fitted
    // in 2-D (reprojection, the jaw contour only across itself), the start is the current identity's
    // landmark vertices aligned to them by PnP. The head's distance then rests on the face's size in
    // the image and the identity's prior: depth is ambiguous, and the figures say by how much.
    bool rgb_only = false;
    // Energies against the expression prior (expression_weight 100 per unit²): 68 landmarks at
    // weight 2 cost 136 per px² of RMS reprojection error.
    // The photometric term (once the albedo exists) in the per-frame stage: weight 30 against 0 / 10 /
    // 100 / 300 (actor 1, 30 frames: head rotation 1.69 / 1.08 / 0.90 / 1.46° against 0.75°,
    // translation 37.4 / 33.0 / 32.1 / 31.5 against 31.4 mm, landmarks 1.74 / 1.61 / 1.52 / 1.60
    // against 1.51 px; expression MAE 0.075 / 0.074 / 0.069 / 0.072 against 0.073).
    std::vector<TrackStage> rgb_stages = {
        {.iterations = 6, .landmark_px_weight = 2.0f, .photometric_weight = 30.0f},
    };
    std::vector<TrackStage> rgb_start_stages = {
        {.iterations = 8, .prior_scale = 10.0f, .landmark_px_weight = 2.0f},
        {.iterations = 8, .landmark_px_weight = 2.0f},
    };
    // The identity is held at the mean in RGB-only mode: 2-D landmarks cannot tell a larger face from a
    // nearer one, and left free (10 frames, as with depth) the identity soaked up dlib's annotation
    // offsets and moved the head away with them (30 frames, actors 1 / 2: translation 151 / 91 mm
    // free, 37 / 22 mm held; rotation 3.2 / 3.1° against 1.7 / 1.7°; expression MAE 0.050 / 0.052
    // against 0.075 / 0.070 — the expressions absorb part of the identity instead). A stronger
    // identity prior sat between (actor 1, weight 50: 1.9°, 45 mm, 0.063).
    int rgb_identity_frames = 0;
    // The photometric term (RGB-only; photometric_model.h): every photometric_stride-th vertex of the
    // dense set (the face fit's fitting set), its albedo averaged over the first albedo_frames tracked
    // frames, Cauchy-robust at photometric_robust (intensity in [0, 1]).
    int photometric_stride = 3;
    int albedo_frames = 10;
    float photometric_robust = 0.05f;
    float photometric_min_gradient = 0.5f;  // |∂r/∂p| in intensity per metre (~1e-3 per px at 0.8 m)
    float photometric_facing_cos = 0.3f;
    // A frame whose start (the previous frame's result) lies farther than this from its landmarks
    // moved fast: its shading and visibility, fixed at the start, would be wrong, so it is fitted to
    // the landmarks alone.
    float photometric_max_start_px = 5.0f;
    float jaw_weight_fraction = 0.3f;   // the 17 jaw contour landmarks' weight × this (a looser definition)
    float landmark_robust_px = 6.0f;    // Cauchy scale of the reprojection error
    // Lost in RGB-only mode: the tracked model's landmarks (17–67) lie farther than this on average
    // from the detected ones after the solve, or the detector found no face.
    float rgb_max_landmark_px = 12.0f;
};

}  // namespace headon::facetrack
