#pragma once
// Refinement (paper §4.3, issue 9 item 6): the calibration sequence re-tracked with the rig, head
// and body separately, so that every calibration frame has its own torso, neck and head pose; these
// poses drive the frame retrieval of video-based rendering. The fusion tracked the whole proxy as
// one rigid body; here the head part (skin weight of the head ≥ ½) and the torso part (torso
// weight ≥ ½) are each aligned to the frame's depth by projective point-to-plane ICP
// (icp::ProxyTracker: raster, depth pyramid and ICP passes, no new kernel), starting from the
// fused pose. The neck, which has too little surface of its own to track, takes half of the head's
// rotation relative to the torso about the neck joint — the chain's own split of a head turn.
#include <array>
#include <functional>
#include <vector>

#include <glm/ext/matrix_double4x4.hpp>

#include "compute/icp/proxy_tracker.h"
#include "engine/io/rig_types.h"
#include "engine/io/rgbd_source.h"
#include "engine/io/sequence.h"

namespace headon::rig {

struct PartRefinementParams {
    icp::ProxyTrackerParams tracker;
    float part_weight = 0.5f;  // a triangle belongs to a part when all its vertices weigh at least this
};

struct PartPoses {
    // Per frame, per part (JointId order): proxy (rest) → the depth camera of the frame.
    std::vector<std::array<glm::dmat4, io::joint_count>> camera_from_part;
    std::vector<float> head_agreement, torso_agreement;  // fraction of the drawn part within the tracker's agreement
    size_t head_triangles = 0, torso_triangles = 0;
};

// The triangles of `proxy` whose vertices all have weight ≥ `min_weight` for `joint`.
io::TriangleMesh part_mesh(const io::TriangleMesh& proxy, const io::SkinWeights& skin, io::JointId joint, float min_weight);

// The neck's pose from the torso's and the head's: half the relative rotation about the neck joint.
glm::dmat4 neck_between(const glm::dmat4& camera_from_torso, const glm::dmat4& camera_from_head, const glm::dvec3& neck_joint);

using RefinementProgress = std::function<void(size_t done, size_t total)>;

// `camera_from_proxy[i]`: the fused pose of frame ids[i] (depth camera). Errors: a part with no
// triangles, a frame that cannot be read, a tracking failure (named by frame).
Result<PartPoses> refine_part_poses(gpu::Context& context, const io::RgbdSource& source, const std::vector<int>& ids,
                                    const std::vector<glm::dmat4>& camera_from_proxy, const io::TriangleMesh& proxy,
                                    const io::SkinWeights& skin, const io::Skeleton& skeleton,
                                    const PartRefinementParams& params = {}, const RefinementProgress& progress = {});

}  // namespace headon::rig

namespace headon::rig {

struct PartPoseErrors {
    // Per part (torso, head): over frames, the rotation error (degrees) and the error of the part's
    // joint (mm) of the refined poses; and the same of the fused whole-proxy poses, for comparison.
    double head_deg_median = 0, head_deg_max = 0, head_mm_median = 0, head_mm_max = 0;
    double torso_deg_median = 0, torso_deg_max = 0, torso_mm_median = 0, torso_mm_max = 0;
    double fused_head_deg_median = 0, fused_head_mm_median = 0;
};

// Against the studio's head_pose and torso_pose (the proxy's frame is frame ids[0]'s depth camera).
// Errors: a frame without the two poses.
Result<PartPoseErrors> evaluate_part_poses(const io::Sequence& sequence, const std::vector<int>& ids, const PartPoses& poses,
                                           const std::vector<glm::dmat4>& fused_camera_from_proxy, const io::Skeleton& skeleton);

}  // namespace headon::rig
