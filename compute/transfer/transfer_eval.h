#pragma once
// The transfer against the synthetic studio's ground truth (issue 9 item 4; docs/accuracy.md,
// "Blendshape transfer"). The truth is the model at the actor's identity and the proxy frame's
// expression, posed by that frame's head pose (facefit::load_face_fit_truth). The ICT model is
// linear, so a target's true displacement at a point does not depend on the identity: what the
// transfer can get wrong is where on the face a proxy vertex is taken to be (the fit's pose and
// shape, the closest-point rule) and the rotation into proxy space.
//
// - delta errors: per target at weight 1, for each proxy vertex given a morph whose true nearest
//   face point (within max_distance_m) is on the face region, |transferred Δ − true Δ at that point|;
//   "interior" vertices have feather weight 1 (the feathering shrinks the rest on purpose);
// - coverage: the fraction of the true narrow face area's vertices whose nearest proxy vertex
//   (within max_distance_m) got a morph (coverage_reached: among those that have a proxy vertex
//   within reach at all, i.e. not counting the proxy's holes and the creases it fused over);
// - deformed: the proxy at a few expressions (each alone at weight 1 over the rest expression)
//   against the true face at that expression: the mean distance from the proxy's moving vertices
//   (true displacement ≥ 1 mm) to the true deformed surface, and, for comparison, from the
//   undeformed proxy.
#include <string>
#include <vector>

#include "compute/face/face_model.h"
#include "compute/facefit/face_fit_eval.h"
#include "compute/transfer/transfer.h"

namespace headon::transfer {

struct TargetError {
    std::string name;
    double mean_mm = 0, p95_mm = 0;  // interior vertices
    double true_mean_mm = 0;         // the true displacements' mean length there, for scale
};

struct DeformedError {
    std::string name;
    uint32_t moving_vertices = 0;
    double deformed_mm = 0, undeformed_mm = 0;
};

struct TransferErrors {
    uint32_t evaluated = 0, interior = 0;  // morphed vertices with a true face point; of those at weight 1
    double delta_mean_mm = 0;              // mean over targets of the per-target interior mean
    double delta_p95_mm = 0;               // mean over targets of the per-target interior p95
    double delta_relative = 0;             // Σ |error| / Σ |true Δ| over interior vertices and targets
    double delta_feathered_mean_mm = 0;    // as delta_mean_mm over every evaluated vertex, feathered deltas
    std::vector<TargetError> targets;      // model order
    double coverage = 0;
    double coverage_reached = 0;  // the same among the vertices that have a proxy vertex within reach
    double rest_mean_mm = 0;  // the undeformed proxy's evaluated vertices to the true rest surface
    std::vector<DeformedError> deformed;
};

TransferErrors evaluate_transfer(const face::FaceModel& model, const io::TriangleMesh& proxy,
                                 const TransferResult& transfer, const facefit::FaceFitTruth& truth,
                                 const TransferParams& params, const std::vector<std::string>& expressions);

}  // namespace headon::transfer
