#include "compute/eval/reconstruction_eval.h"

#include <algorithm>
#include <cmath>

#include "compute/common/gpu_run.h"
#include "compute/raster/raster_passes.h"
#include "engine/io/sequence.h"
#include "engine/io/sequence_json.h"
#include "engine/util/rotation.h"
#include "engine/util/statistics.h"

namespace headon::eval {

namespace {

double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

}  // namespace

ActorPoseErrors actor_pose_errors(std::span<const glm::dmat4> torso_to_camera, std::span<const glm::dmat4> camera_to_first) {
    std::vector<double> rot_deg, trans_mm, actor_mm;
    const size_t n = std::min(torso_to_camera.size(), camera_to_first.size());
    for (size_t i = 0; i < n; ++i) {
        const glm::dmat4 truth = torso_to_camera[0] * glm::inverse(torso_to_camera[i]);
        const glm::dmat4 error = glm::inverse(truth) * camera_to_first[i];
        rot_deg.push_back(rotation_angle_deg(error));
        trans_mm.push_back(1000.0 * glm::length(glm::dvec3(error[3])));
        const glm::dvec4 joint_i(glm::dvec3(torso_to_camera[i][3]), 1.0);  // the torso joint in camera i
        actor_mm.push_back(1000.0 * glm::length(glm::dvec3(camera_to_first[i] * joint_i) - glm::dvec3(truth * joint_i)));
    }
    return {.rot_median_deg = median(rot_deg),
            .rot_max_deg = max_of(rot_deg),
            .trans_median_mm = median(trans_mm),
            .trans_max_mm = max_of(trans_mm),
            .actor_median_mm = median(actor_mm),
            .actor_max_mm = max_of(actor_mm)};
}

void mark_seen_triangles(std::span<const uint32_t> triangle_ids, std::span<const float> rendered_depth_m,
                         const Image<uint16_t>& sensor_depth_mm, double max_depth_m, double tolerance_m,
                         std::vector<uint8_t>& seen) {
    const size_t n = std::min({triangle_ids.size(), rendered_depth_m.size(), sensor_depth_mm.pixels.size()});
    for (size_t p = 0; p < n; ++p) {
        const double sensor = sensor_depth_mm.pixels[p] * 0.001;
        if (triangle_ids[p] >= seen.size() || sensor <= 0 || sensor > max_depth_m) continue;
        if (std::abs(sensor - rendered_depth_m[p]) < tolerance_m) seen[triangle_ids[p]] = 1;
    }
}

SurfaceErrors surface_errors(const io::TriangleMesh& reconstruction, const io::TriangleMesh& truth,
                             std::span<const uint8_t> truth_vertex_seen) {
    const mesh::MeshDistance to_truth(truth);
    const mesh::MeshDistance to_reconstruction(reconstruction);
    std::vector<double> accuracy, completeness;
    for (const auto& p : reconstruction.positions) accuracy.push_back(1000.0 * to_truth.distance(glm::dvec3(p)));
    for (size_t v = 0; v < truth.positions.size() && v < truth_vertex_seen.size(); ++v)
        if (truth_vertex_seen[v]) completeness.push_back(1000.0 * to_reconstruction.distance(glm::dvec3(truth.positions[v])));
    return {mesh::distance_stats(std::move(accuracy)), mesh::distance_stats(std::move(completeness))};
}

Result<nlohmann::json> evaluate_reconstruction(gpu::Context& context, graph::TransientPool& pool,
                                               const ReconstructionEvalInput& in) {
    auto sequence = io::open_sequence(in.sequence_dir, {.check_image_headers = false});
    if (!sequence) return sequence.error();
    if (sequence->groundtruth.empty())
        return make_error("--groundtruth: " + in.sequence_dir.string() + " has no ground truth");
    if (in.ids.empty() || in.camera_to_first.size() != in.ids.size() || !in.mesh || !in.source)
        return make_error("reconstruction evaluation: no frames, or not one estimated pose per frame");
    const Intrinsics k = in.source->intrinsics();

    // torso_to_camera per frame used, and frame 0's (the mesh's frame).
    const std::filesystem::path gt_file = in.sequence_dir / io::kGroundTruthJson;
    auto torso_pose = [&](int id) -> Result<glm::dmat4> {
        const io::FrameGroundTruth& gt = io::frame_groundtruth(*sequence, size_t(id));
        const std::string what = "frame " + std::to_string(id);
        if (!gt.extra.contains("torso_pose") || !gt.extra["torso_pose"].contains("torso_to_camera"))
            return make_error(gt_file.string() + ": " + what + " has no torso_pose.torso_to_camera (a body-calibration sequence has)");
        if (gt.extra["torso_pose"].value("camera", "depth") != "depth")
            return make_error(gt_file.string() + ": " + what + ": torso_pose is not in the depth camera");
        return io::parse_rigid_rows(gt.extra["torso_pose"]["torso_to_camera"], gt_file, what + ".torso_pose.torso_to_camera");
    };
    auto torso_0 = torso_pose(0);
    if (!torso_0) return torso_0.error();
    std::vector<glm::dmat4> torso(in.ids.size());
    for (size_t i = 0; i < in.ids.size(); ++i) {
        auto pose = torso_pose(in.ids[i]);
        if (!pose) return pose.error();
        torso[i] = *pose;
    }
    const ActorPoseErrors poses = actor_pose_errors(torso, in.camera_to_first);

    // The ground-truth mesh, in the first camera.
    const io::FrameGroundTruth& gt0 = io::frame_groundtruth(*sequence, 0);
    const std::string mesh_name = gt0.extra.value("mesh", std::string("groundtruth/meshes/000000.ply"));
    auto gt_mesh = io::read_ply(in.sequence_dir / mesh_name);
    if (!gt_mesh) return gt_mesh.error();
    if (gt_mesh->triangles.empty()) return make_error(mesh_name + ": the ground-truth mesh has no triangles");
    const glm::dmat4 first_from_0 = torso[0] * glm::inverse(*torso_0);
    for (auto& p : gt_mesh->positions) p = glm::vec3(first_from_0 * glm::dvec4(p, 1.0));
    gt_mesh->normals.clear();

    // Which ground-truth triangles the sensor saw.
    std::vector<glm::vec4> positions;
    for (const auto& p : gt_mesh->positions) positions.emplace_back(p, 1.0f);
    std::vector<glm::uvec4> triangles;
    for (const auto& t : gt_mesh->triangles) triangles.emplace_back(t, 0u);
    std::vector<uint8_t> seen(gt_mesh->triangles.size(), 0);
    int frames_checked = 0;
    for (size_t i = 0; i < in.ids.size(); i += size_t(std::max(in.visibility_stride, 1))) {
        auto frame = in.source->load(in.ids[i], false);
        if (!frame) return frame.error();
        const glm::dmat4 truth_camera_to_first = torso[0] * glm::inverse(torso[i]);
        std::vector<float> depth;
        std::vector<uint32_t> ids;
        auto ok = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
            raster::MeshRasterInput mesh{gpu_run::upload(graph, "eval.positions", positions),
                                         gpu_run::upload(graph, "eval.triangles", triangles),
                                         uint32_t(triangles.size()), glm::mat4(glm::inverse(truth_camera_to_first)), 0, {}};
            raster::RasterTargets targets = raster::add_mesh_raster(graph, {k, 0.05f}, mesh);
            gpu_run::read_into(graph, "eval.depth", graph.copy_image_to_new_buffer("eval.depth.copy", targets.depth), depth);
            gpu_run::read_into(graph, "eval.ids", graph.copy_image_to_new_buffer("eval.ids.copy", targets.triangle_id), ids);
        });
        if (!ok) return ok.error();
        mark_seen_triangles(ids, depth, frame->depth_mm, in.max_depth_m, in.visibility_tolerance_m, seen);
        ++frames_checked;
    }
    std::vector<uint8_t> vertex_seen(gt_mesh->positions.size(), 0);
    for (size_t t = 0; t < seen.size(); ++t)
        if (seen[t])
            for (int c = 0; c < 3; ++c) vertex_seen[gt_mesh->triangles[t][c]] = 1;

    const SurfaceErrors surface = surface_errors(*in.mesh, *gt_mesh, vertex_seen);
    const mesh::DistanceStats& a = surface.accuracy;
    const mesh::DistanceStats& c = surface.completeness;
    return nlohmann::json{
        {"surface_mean_mm", a.mean},
        {"surface_p95_mm", a.p95},
        {"surface_max_mm", a.max},
        {"surface_vertices", a.count},
        {"completeness_mean_mm", c.mean},
        {"completeness_p95_mm", c.p95},
        {"completeness_max_mm", c.max},
        {"groundtruth_vertices_seen", c.count},
        {"groundtruth_vertices", gt_mesh->positions.size()},
        {"visibility_frames", frames_checked},
        {"pose_rot_median_deg", poses.rot_median_deg},
        {"pose_trans_median_mm", poses.trans_median_mm},
        {"pose_rot_max_deg", poses.rot_max_deg},
        {"pose_trans_max_mm", poses.trans_max_mm},
        {"pose_actor_median_mm", poses.actor_median_mm},
        {"pose_actor_max_mm", poses.actor_max_mm},
    };
}

}  // namespace headon::eval
