#pragma once
// `headon eval torso`: the torso tracker (torso_tracker.h) run over a recorded sequence the way the
// source tracking runs it — the first frames build the proxy, every later frame is tracked from the
// previous pose — with the neck line of each frame from the studio's truth (landmarks_2d) or from
// dlib's landmarks (compute/landmarks, the path a live source takes).
//
// Against the truth (a synthetic sequence's torso_pose.torso_to_camera) the tracked motion and the
// true motion are both taken relative to the first tracked frame s: err_k = ∠(T̂_k T̂_s⁻¹, T_k T_s⁻¹),
// and the translation error is measured at the proxy's centroid (a rotation error about the camera's
// origin would otherwise read as metres). Relative to s, not to the averaged frames, because the
// torso may move while they are averaged, which leaves the proxy's rest pose defined only up to that
// motion. Without a truth (Biwi) only the track's spread is reported: the rotation of each frame
// relative to the first tracked one.
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "compute/body/torso_tracker.h"

namespace headon::body {

enum class NeckSource { truth, dlib };

struct TorsoEvalOptions {
    NeckSource neck = NeckSource::truth;
    TorsoParams params;
    std::filesystem::path landmark_model;  // dlib's predictor; empty: its default
    std::filesystem::path overlay;         // a JPEG of the proxy over the last tracked frame; empty: none
    int max_frames = 0;                    // only the first max_frames frames; 0: all
    // Hand the colour to the tracker (registered sequences only: Biwi's colour is another camera).
    bool use_color = false;
};

struct TorsoFrameResult {
    int frame = 0;
    glm::dmat4 camera_from_rest{1.0};
    bool lost = false;
    float inliers = 0;
    uint32_t steps = 0, rejected_steps = 0;  // the ICP's Gauss–Newton steps taken and skipped
    double ms = 0;
    std::optional<double> rot_err_deg, trans_err_mm;  // with a truth
    double rot_from_first_deg = 0;                     // the track's own rotation since the first tracked frame
};

struct TorsoEvaluation {
    int calibration_frames = 0, tracked_frames = 0, lost_frames = 0, frames_without_face = 0;
    size_t proxy_vertices = 0, proxy_triangles = 0;
    int proxy_pixels = 0, cut_row = 0;
    bool has_truth = false;
    double rot_median_deg = 0, rot_max_deg = 0, trans_median_mm = 0, trans_max_mm = 0;
    double truth_rot_max_deg = 0;  // how far the torso really turned (context for the errors)
    double spread_rot_median_deg = 0, spread_rot_max_deg = 0;
    double ms_per_frame = 0;  // track() per frame: the ICP, its upload and readback
    std::vector<TorsoFrameResult> frames;
};

using TorsoEvalProgress = std::function<void(size_t done, size_t total)>;

// Errors name the sequence or file: no sequence or no depth, a truth without torso_pose or
// landmarks_2d (truth neck), no colour or no face at all (dlib neck), a proxy that cannot be built.
Result<TorsoEvaluation> evaluate_torso(gpu::Context& context, const std::filesystem::path& sequence_dir,
                                       const TorsoEvalOptions& options, const TorsoEvalProgress& progress = {});

}  // namespace headon::body
