#pragma once
// A fused mesh and its poses against a synthetic body-calibration sequence's ground truth
// (`headon reconstruct --groundtruth`; docs/reconstruction.md states the measures).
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
// cut and within `visibility_tolerance_m` of the rendered depth).
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "compute/mesh/mesh_distance.h"
#include "engine/gpu/context.h"
#include "engine/graph/frame_graph.h"
#include "engine/io/mesh_file.h"
#include "engine/io/rgbd_source.h"
#include "engine/util/image.h"

namespace headon::eval {

// --- The measures, on data in memory (unit-tested without a GPU) ---

struct ActorPoseErrors {
    double rot_median_deg = 0, rot_max_deg = 0;
    double trans_median_mm = 0, trans_max_mm = 0;  // at the camera
    double actor_median_mm = 0, actor_max_mm = 0;  // at the torso joint
};
// torso_to_camera[i]: the true actor pose of frame i; camera_to_first[i]: the estimated camera pose
// relative to frame 0 of the lists (the same length).
ActorPoseErrors actor_pose_errors(std::span<const glm::dmat4> torso_to_camera, std::span<const glm::dmat4> camera_to_first);

// Marks in `seen` (one flag per triangle) the triangles whose rendering agrees with the sensor: a
// pixel with a triangle id, sensor depth in (0, max_depth_m] and |sensor − rendered| < tolerance_m.
// The images are row-major of one size (ids/depth as the raster pass reads them back).
void mark_seen_triangles(std::span<const uint32_t> triangle_ids, std::span<const float> rendered_depth_m,
                         const Image<uint16_t>& sensor_depth_mm, double max_depth_m, double tolerance_m,
                         std::vector<uint8_t>& seen);

struct SurfaceErrors {
    mesh::DistanceStats accuracy;      // reconstruction → truth, mm
    mesh::DistanceStats completeness;  // seen truth vertices → reconstruction, mm
};
// `truth_vertex_seen`: one flag per truth vertex; both meshes need triangles.
SurfaceErrors surface_errors(const io::TriangleMesh& reconstruction, const io::TriangleMesh& truth,
                             std::span<const uint8_t> truth_vertex_seen);

// --- The whole evaluation of a sequence folder ---

struct ReconstructionEvalInput {
    std::filesystem::path sequence_dir;
    const io::RgbdSource* source = nullptr;       // for the sensor's depth (visibility)
    std::vector<int> ids;                         // the frames fused, in order
    std::vector<glm::dmat4> camera_to_first;      // estimated, one per id
    const io::TriangleMesh* mesh = nullptr;       // the fused mesh, first camera's frame, metres
    double max_depth_m = 4.0;
    int visibility_stride = 10;
    double visibility_tolerance_m = 0.02;
};

// The JSON keys surface_mean_mm, surface_p95_mm (reconstruction → truth), completeness_mean_mm,
// completeness_p95_mm (truth → reconstruction), pose_rot_median_deg, pose_trans_median_mm, maxima
// and counts. Errors: no ground truth, no torso pose for a frame, the ground-truth mesh missing.
Result<nlohmann::json> evaluate_reconstruction(gpu::Context& context, graph::TransientPool& pool,
                                               const ReconstructionEvalInput& input);

}  // namespace headon::eval
