#include "apps/headon/reconstruct_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "compute/common/gpu_run.h"
#include "compute/mesh/mesh_distance.h"
#include "compute/raster/raster_passes.h"
#include "engine/io/sequence.h"

namespace headon::cli {

namespace {

// A 4×4 matrix stored as rows (docs/formats.md).
Result<glm::dmat4> matrix_from_rows(const nlohmann::json& rows, const std::string& what) {
    if (!rows.is_array() || rows.size() != 4) return make_error(what + ": not a 4×4 matrix");
    glm::dmat4 m(1.0);
    for (int r = 0; r < 4; ++r) {
        if (!rows[r].is_array() || rows[r].size() != 4) return make_error(what + ": not a 4×4 matrix");
        for (int c = 0; c < 4; ++c) {
            if (!rows[r][c].is_number()) return make_error(what + ": not a 4×4 matrix");
            m[c][r] = rows[r][c].get<double>();
        }
    }
    return m;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    const size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + mid, v.end());
    double m = v[mid];
    if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + mid));
    return m;
}

double rotation_angle_deg(const glm::dmat4& m) {
    const double c = std::clamp((m[0][0] + m[1][1] + m[2][2] - 1.0) / 2.0, -1.0, 1.0);
    return glm::degrees(std::acos(c));
}

}  // namespace

Result<nlohmann::json> evaluate_reconstruction(gpu::Context& context, graph::TransientPool& pool,
                                               const ReconstructionEvalInput& in) {
    auto sequence = io::open_sequence(in.sequence_dir, {.check_image_headers = false});
    if (!sequence) return sequence.error();
    if (sequence->groundtruth.empty())
        return make_error("--groundtruth: " + in.sequence_dir.string() + " has no ground truth");
    const Intrinsics k = in.source->intrinsics();

    // torso_to_camera per frame used, and frame 0's (the mesh's frame).
    auto torso_pose = [&](int id) -> Result<glm::dmat4> {
        const io::FrameGroundTruth& gt = io::frame_groundtruth(*sequence, size_t(id));
        const std::string what = in.sequence_dir.string() + "/" + io::kGroundTruthJson + ": frame " + std::to_string(id);
        if (!gt.extra.contains("torso_pose") || !gt.extra["torso_pose"].contains("torso_to_camera"))
            return make_error(what + " has no torso_pose.torso_to_camera (a body-calibration sequence has)");
        if (gt.extra["torso_pose"].value("camera", "depth") != "depth")
            return make_error(what + ": torso_pose is not in the depth camera");
        return matrix_from_rows(gt.extra["torso_pose"]["torso_to_camera"], what + " torso_to_camera");
    };
    auto torso_0 = torso_pose(0);
    if (!torso_0) return torso_0.error();
    auto torso_first = torso_pose(in.ids.front());
    if (!torso_first) return torso_first.error();

    // Poses.
    std::vector<glm::dmat4> truth(in.ids.size());
    std::vector<double> rot_deg, trans_mm, actor_mm;
    for (size_t i = 0; i < in.ids.size(); ++i) {
        auto torso_i = torso_pose(in.ids[i]);
        if (!torso_i) return torso_i.error();
        truth[i] = *torso_first * glm::inverse(*torso_i);
        const glm::dmat4 error = glm::inverse(truth[i]) * in.camera_to_first[i];
        rot_deg.push_back(rotation_angle_deg(error));
        trans_mm.push_back(1000.0 * glm::length(glm::dvec3(error[3])));
        const glm::dvec3 joint_i((*torso_i)[3]);  // the torso joint in camera i
        actor_mm.push_back(1000.0 * glm::length(glm::dvec3(in.camera_to_first[i] * glm::dvec4(joint_i, 1.0)) -
                                                glm::dvec3(truth[i] * glm::dvec4(joint_i, 1.0))));
    }

    // The ground-truth mesh, in the first camera.
    const io::FrameGroundTruth& gt0 = io::frame_groundtruth(*sequence, 0);
    const std::string mesh_name = gt0.extra.value("mesh", std::string("groundtruth/meshes/000000.ply"));
    auto gt_mesh = io::read_ply(in.sequence_dir / mesh_name);
    if (!gt_mesh) return gt_mesh.error();
    if (gt_mesh->triangles.empty()) return make_error(mesh_name + ": the ground-truth mesh has no triangles");
    const glm::dmat4 first_from_0 = *torso_first * glm::inverse(*torso_0);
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
        std::vector<float> depth;
        std::vector<uint32_t> ids;
        auto ok = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
            raster::MeshRasterInput mesh{gpu_run::upload(graph, "eval.positions", positions),
                                         gpu_run::upload(graph, "eval.triangles", triangles),
                                         uint32_t(triangles.size()), glm::mat4(glm::inverse(truth[i])), 0, {}};
            raster::RasterTargets targets = raster::add_mesh_raster(graph, {k, 0.05f}, mesh);
            gpu_run::read_into(graph, "eval.depth", graph.copy_image_to_new_buffer("eval.depth.copy", targets.depth), depth);
            gpu_run::read_into(graph, "eval.ids", graph.copy_image_to_new_buffer("eval.ids.copy", targets.triangle_id), ids);
        });
        if (!ok) return ok.error();
        for (size_t p = 0; p < ids.size() && p < frame->depth_mm.pixels.size(); ++p) {
            const double sensor = frame->depth_mm.pixels[p] * 0.001;
            if (ids[p] >= seen.size() || sensor <= 0 || sensor > in.max_depth_m) continue;
            if (std::abs(sensor - depth[p]) < 0.02) seen[ids[p]] = 1;
        }
        ++frames_checked;
    }
    std::vector<uint8_t> vertex_seen(gt_mesh->positions.size(), 0);
    for (size_t t = 0; t < seen.size(); ++t)
        if (seen[t])
            for (int c = 0; c < 3; ++c) vertex_seen[gt_mesh->triangles[t][c]] = 1;

    // Distances.
    const mesh::MeshDistance to_truth(*gt_mesh);
    const mesh::MeshDistance to_reconstruction(*in.mesh);
    std::vector<double> accuracy, completeness;
    for (const auto& p : in.mesh->positions) accuracy.push_back(1000.0 * to_truth.distance(glm::dvec3(p)));
    for (size_t v = 0; v < gt_mesh->positions.size(); ++v)
        if (vertex_seen[v]) completeness.push_back(1000.0 * to_reconstruction.distance(glm::dvec3(gt_mesh->positions[v])));
    const mesh::DistanceStats a = mesh::distance_stats(accuracy);
    const mesh::DistanceStats c = mesh::distance_stats(completeness);
    auto max_of = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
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
        {"pose_rot_median_deg", median(rot_deg)},
        {"pose_trans_median_mm", median(trans_mm)},
        {"pose_rot_max_deg", max_of(rot_deg)},
        {"pose_trans_max_mm", max_of(trans_mm)},
        {"pose_actor_median_mm", median(actor_mm)},
        {"pose_actor_max_mm", max_of(actor_mm)},
    };
}

}  // namespace headon::cli
