#include "compute/rig/part_refinement.h"

#include <algorithm>

#include <glm/gtc/quaternion.hpp>

#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"
#include "engine/util/rotation.h"

namespace headon::rig {

io::TriangleMesh part_mesh(const io::TriangleMesh& proxy, const io::SkinWeights& skin, io::JointId joint, float min_weight) {
    io::TriangleMesh part;
    part.positions = proxy.positions;  // vertices kept whole: indices stay the proxy's
    part.normals = proxy.normals;
    const int j = int(joint);
    for (const glm::uvec3& t : proxy.triangles)
        if (skin[t.x][j] >= min_weight && skin[t.y][j] >= min_weight && skin[t.z][j] >= min_weight) part.triangles.push_back(t);
    return part;
}

glm::dmat4 neck_between(const glm::dmat4& camera_from_torso, const glm::dmat4& camera_from_head, const glm::dvec3& neck_joint) {
    // In the torso's rest frame the head's motion is relative = torso⁻¹ · head; keep half its rotation about the neck joint.
    const glm::dmat4 relative = glm::inverse(camera_from_torso) * camera_from_head;
    const glm::dquat half = glm::slerp(glm::dquat(1, 0, 0, 0), glm::quat_cast(glm::dmat3(relative)), 0.5);
    glm::dmat4 about(glm::mat3_cast(half));
    about[3] = glm::dvec4(neck_joint - glm::dmat3(about) * neck_joint, 1.0);
    return camera_from_torso * about;
}

Result<PartPoses> refine_part_poses(gpu::Context& context, const io::RgbdSource& source, const std::vector<int>& ids,
                                    const std::vector<glm::dmat4>& camera_from_proxy, const io::TriangleMesh& proxy,
                                    const io::SkinWeights& skin, const io::Skeleton& skeleton,
                                    const PartRefinementParams& params, const RefinementProgress& progress) {
    if (ids.size() != camera_from_proxy.size()) return make_error("refinement: one fused pose per frame is needed");
    if (skin.size() != proxy.positions.size()) return make_error("refinement: skin weights of another vertex count");
    const io::TriangleMesh head = part_mesh(proxy, skin, io::JointId::head, params.part_weight);
    const io::TriangleMesh torso = part_mesh(proxy, skin, io::JointId::torso, params.part_weight);
    if (head.triangles.empty() || torso.triangles.empty())
        return make_error("refinement: the skinning leaves the " + std::string(head.triangles.empty() ? "head" : "torso") +
                          " without a triangle of its own");
    auto head_tracker = icp::ProxyTracker::create(context, source.intrinsics(), head, params.tracker);
    if (!head_tracker) return head_tracker.error();
    auto torso_tracker = icp::ProxyTracker::create(context, source.intrinsics(), torso, params.tracker);
    if (!torso_tracker) return torso_tracker.error();
    PartPoses out;
    out.head_triangles = head.triangles.size();
    out.torso_triangles = torso.triangles.size();
    const glm::dvec3 neck_joint = skeleton.rest_positions[size_t(io::JointId::neck)];
    for (size_t i = 0; i < ids.size(); ++i) {
        auto frame = source.load(ids[i], false);
        if (!frame) return frame.error();
        auto h = (*head_tracker)->align(frame->depth_mm, camera_from_proxy[i]);
        if (!h) return make_error("refinement, frame " + std::to_string(ids[i]) + " (head): " + h.error().reason);
        auto t = (*torso_tracker)->align(frame->depth_mm, camera_from_proxy[i]);
        if (!t) return make_error("refinement, frame " + std::to_string(ids[i]) + " (torso): " + t.error().reason);
        std::array<glm::dmat4, io::joint_count> parts;
        parts[size_t(io::JointId::torso)] = t->camera_from_proxy;
        parts[size_t(io::JointId::head)] = h->camera_from_proxy;
        parts[size_t(io::JointId::neck)] = neck_between(t->camera_from_proxy, h->camera_from_proxy, neck_joint);
        out.camera_from_part.push_back(parts);
        out.head_agreement.push_back(float(h->agreement));
        out.torso_agreement.push_back(float(t->agreement));
        if (progress) progress(i + 1, ids.size());
    }
    return out;
}

}  // namespace headon::rig

namespace headon::rig {

namespace {

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
}
double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

}  // namespace

Result<PartPoseErrors> evaluate_part_poses(const io::Sequence& sequence, const std::vector<int>& ids, const PartPoses& poses,
                                           const std::vector<glm::dmat4>& fused_camera_from_proxy, const io::Skeleton& skeleton) {
    if (ids.empty() || poses.camera_from_part.size() != ids.size() || fused_camera_from_proxy.size() != ids.size())
        return make_error("refinement evaluation: one pose per frame is needed");
    auto truth_of = [&](int id) -> Result<std::pair<glm::dmat4, glm::dmat4>> {
        const io::FrameGroundTruth& g = io::frame_groundtruth(sequence, size_t(id));
        if (!g.head_pose || !g.head_pose->head_to_camera || !g.extra.contains("torso_pose"))
            return make_error(quoted(sequence.dir) + ": frame " + std::to_string(id) + " has no head and torso pose in its ground truth");
        auto torso = io::parse_rigid_rows(g.extra["torso_pose"].at("torso_to_camera"), sequence.dir / io::kGroundTruthJson,
                                          "torso_pose.torso_to_camera");
        if (!torso) return torso.error();
        return std::pair{*g.head_pose->head_to_camera, *torso};
    };
    auto first = truth_of(ids[0]);
    if (!first) return first.error();
    const glm::dvec3 head_joint = skeleton.rest_positions[size_t(io::JointId::head)];
    const glm::dvec3 torso_joint = skeleton.rest_positions[size_t(io::JointId::torso)];
    std::vector<double> head_deg, head_mm, torso_deg, torso_mm, fused_deg, fused_mm;
    for (size_t i = 0; i < ids.size(); ++i) {
        auto truth = truth_of(ids[i]);
        if (!truth) return truth.error();
        // The true motion of each part's rest geometry (proxy = frame ids[0]'s camera) into frame i's camera.
        const glm::dmat4 head_truth = truth->first * glm::inverse(first->first);
        const glm::dmat4 torso_truth = truth->second * glm::inverse(first->second);
        const auto& parts = poses.camera_from_part[i];
        const glm::dmat4& head = parts[size_t(io::JointId::head)];
        const glm::dmat4& torso = parts[size_t(io::JointId::torso)];
        auto at = [](const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); };
        head_deg.push_back(rotation_between_deg(head, head_truth));
        head_mm.push_back(1e3 * glm::distance(at(head, head_joint), at(head_truth, head_joint)));
        torso_deg.push_back(rotation_between_deg(torso, torso_truth));
        torso_mm.push_back(1e3 * glm::distance(at(torso, torso_joint), at(torso_truth, torso_joint)));
        fused_deg.push_back(rotation_between_deg(fused_camera_from_proxy[i], head_truth));
        fused_mm.push_back(1e3 * glm::distance(at(fused_camera_from_proxy[i], head_joint), at(head_truth, head_joint)));
    }
    PartPoseErrors e;
    e.head_deg_median = median(head_deg), e.head_deg_max = max_of(head_deg);
    e.head_mm_median = median(head_mm), e.head_mm_max = max_of(head_mm);
    e.torso_deg_median = median(torso_deg), e.torso_deg_max = max_of(torso_deg);
    e.torso_mm_median = median(torso_mm), e.torso_mm_max = max_of(torso_mm);
    e.fused_head_deg_median = median(fused_deg), e.fused_head_mm_median = median(fused_mm);
    return e;
}

}  // namespace headon::rig
