#pragma once
// `headon reconstruct --groundtruth`: a fused mesh and its poses against a synthetic sequence's
// ground truth (docs/synthetic.md; docs/reconstruction.md states the measures).
//
// Poses: frame i's estimated camera_i → first-camera pose against the truth
// torso_to_camera_first · inverse(torso_to_camera_i) (the body-calibration actor is rigid, the
// camera static, so the actor's motion seen from the camera is the inverse of the camera's motion
// about a static actor). Error E = inverse(truth) · estimate: its rotation angle and its translation
// (at the camera), and how far the estimate moves the torso joint (at the actor).
// Surface: the ground-truth mesh of frame 0 (groundtruth/meshes/000000.ply, the complete posed
// actor) brought into the first camera; reconstruction → truth: every vertex of the fused mesh,
// exact point-to-triangle distance (compute/mesh/mesh_distance.h); truth → reconstruction: every
// ground-truth vertex of a triangle the sensor saw (rendered by the raster pass in every
// `visibility_stride`-th frame at its true pose, where the sensor's depth is valid, within the depth
// cut and within 2 cm of the rendered depth).
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "engine/gpu/context.h"
#include "engine/graph/frame_graph.h"
#include "engine/io/mesh_file.h"
#include "engine/io/rgbd_source.h"

namespace headon::cli {

struct ReconstructionEvalInput {
    std::filesystem::path sequence_dir;
    const io::RgbdSource* source = nullptr;       // for the sensor's depth (visibility)
    std::vector<int> ids;                         // the frames fused, in order
    std::vector<glm::dmat4> camera_to_first;      // estimated, one per id
    const io::TriangleMesh* mesh = nullptr;       // the fused mesh, first camera's frame, metres
    double max_depth_m = 4.0;
    int visibility_stride = 10;
};

// The JSON keys surface_mean_mm, surface_p95_mm (reconstruction → truth), completeness_mean_mm,
// completeness_p95_mm (truth → reconstruction), pose_rot_median_deg, pose_trans_median_mm, maxima
// and counts. Errors: no ground truth, no torso pose for a frame, the ground-truth mesh missing.
Result<nlohmann::json> evaluate_reconstruction(gpu::Context& context, graph::TransientPool& pool,
                                               const ReconstructionEvalInput& input);

}  // namespace headon::cli
