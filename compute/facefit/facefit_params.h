#pragma once
// Parameters of the face-model fit (facefit_passes.h). Energies are in units of (residual / 1 mm)²:
// a dense constraint whose vertex is 1 mm off its plane costs `plane_weight`.
#include <vector>

namespace headon::facefit {

// One Levenberg–Marquardt run with fixed correspondence rules (their energies are comparable only
// while the pruning stays the same, so a tighter rule starts a new stage).
struct FitStage {
    int iterations = 8;
    float max_distance_m = 0.01f;    // closest points farther away are pruned (≤ the grid cell)
    float max_normal_angle_deg = 45; // model and proxy normals further apart are pruned
    float point_weight = 1.0f;       // per dense constraint, per mm² (point-to-point)
    float plane_weight = 1.0f;       // per dense constraint, per mm² (point-to-plane)
    float landmark_weight = 20.0f;   // per landmark, per mm² (point-to-point to its lifted position)
    float robust_scale_m = 0.002f;   // dense matches at distance d weigh 1 / (1 + (d / scale)²)
    float prior_scale = 1.0f;        // the regulariser's weights × this during the stage
};

struct FaceFitParams {
    // Coarse to fine: far-reaching correspondences and the landmarks first, tight pruning once the face
    // is on the proxy; and in the prior as in the correspondences: the first stage holds the identity close
    // to the mean (prior × 100) while the pose and the broad shape settle, so the face is not bent
    // into a local minimum before it sits on the proxy; the prior then relaxes to its statistical
    // weight. Chosen on actors 1–5 (docs/accuracy.md, "Face fit"): mean 2.68 → 1.85 mm; unseen 7, 8: 1.55, 1.59.
    // The lifted landmarks place the rigid start and steer the coarse stage only: dlib's points sit
    // 3–5 mm from the model's landmark vertices in 3-D (its annotation convention, not noise), so a
    // landmark term that stays on pulls the face off the proxy.
    std::vector<FitStage> stages = {
        {.iterations = 12, .max_distance_m = 0.02f, .max_normal_angle_deg = 60, .landmark_weight = 0.5f,
         .prior_scale = 100.0f},
        {.iterations = 8, .max_distance_m = 0.01f, .max_normal_angle_deg = 50, .landmark_weight = 0.0f,
         .prior_scale = 10.0f},
        {.iterations = 10, .max_distance_m = 0.006f, .max_normal_angle_deg = 45, .landmark_weight = 0.0f},
    };
    // The statistical prior: identity ~ N(0, 1) and expressions near 0, E_reg = w_id Σα² + w_ex Σδ².
    // The body calibration is a neutral face; the blendshapes are there to absorb a small departure
    // from it (paper §4.3), not to shape the face. At w_ex = 5 a blendshape at 0.2 cost 0.2, less than
    // one σ of one identity mode, so the 53 blendshapes acted as 53 more shape modes and took over
    // part of the identity: neutral actors ended with Σδ = 2.4–4.4 and the shape error grew
    // tangentially (docs/accuracy.md, "Face fit"). 500 (σ_δ ≈ 0.045 on the identity's scale) leaves
    // Σδ ≈ 0.2–0.4; chosen among 5 / 50 / 100 / 500 on actors 1–5, checked on actors 7, 8, 11, 12.
    float identity_weight = 1.0f;
    float expression_weight = 500.0f;
    float lambda_initial = 1e-3f;
    // Every dense_stride-th vertex of the fitting set is a dense constraint: the ICT face has ~2 mm
    // between vertices, the proxy's marching cubes ~4 mm, so every third one still samples the proxy
    // at its own resolution, and the normal equations cost a third.
    int dense_stride = 3;
    // Dense constraints only up to this far above the brows (model space): the upper forehead is
    // where hair covers the face, and there the proxy is hair (measured: 1.52 against 2.08 mm on
    // actor 1, 2.22 against 2.25 on actor 2, 4.46 against 4.34 on actor 3 without the limit).
    float forehead_limit_m = 0.015f;  // Marquardt damping at the start of each stage (scaled system)
    // Grid cell of the closest-point search: the largest stage distance.
    float grid_cell_m() const {
        float cell = 0.0f;
        for (const FitStage& s : stages) cell = cell > s.max_distance_m ? cell : s.max_distance_m;
        return cell;
    }
};

}  // namespace headon::facefit
