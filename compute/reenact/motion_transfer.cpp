#include "compute/reenact/motion_transfer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "compute/body/pose_fit.h"
#include "compute/eval/trajectory_metrics.h"
#include "compute/reenact/rig_face_fit.h"
#include "engine/util/quoted.h"

namespace headon::reenact {

namespace {

glm::dmat4 translation(const glm::dvec3& t) {
    glm::dmat4 m(1.0);
    m[3] = glm::dvec4(t, 1.0);
    return m;
}

glm::dmat4 rotation_of(const glm::dmat4& m) { return glm::dmat4(glm::dmat3(m)); }

glm::dvec3 apply(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }

// The face correction's rounds: each leaves the neck's share of the last error (≤ 0.3 on the rigs
// measured), so 8 reach 0.02° from any turn a head makes.
constexpr int k_face_rounds = 8;
constexpr double k_face_tolerance_deg = 0.02;

}  // namespace

Result<MotionTransfer> MotionTransfer::create(const io::RigBundle& rig, TransferReference reference,
                                              const TransferToggles& toggles) {
    const std::filesystem::path file = rig.dir / "rig.json";
    auto fit = read_rig_face_fit(rig);
    if (!fit) return fit.error();
    if (rig.keyframes.empty()) return make_error(quoted(file) + ": the rig has no keyframes");

    MotionTransfer t;
    t.m_skeleton = rig.mesh.skeleton;
    t.m_reference = reference;
    t.m_toggles = toggles;
    t.m_face_inverse = glm::inverse(fit->model_to_proxy);
    if (!fit->frontal_frame) return make_error(quoted(file) + " has no stages.face_fit.frontal_frame: the target's reference frame");
    // The keyframe of the frontal frame, or the nearest one when keyframes were thinned.
    const size_t wanted = *fit->frontal_frame;
    const io::RigKeyframe* best = &rig.keyframes.front();
    for (const io::RigKeyframe& k : rig.keyframes)
        if (std::llabs(long(k.frame) - long(wanted)) < std::llabs(long(best->frame) - long(wanted))) best = &k;
    // Keyframe parts go into the colour camera; the rig's motions are proxy → depth camera.
    const glm::dmat4 depth_from_colour = glm::inverse(rig.depth_to_colour);
    t.m_frontal_torso = depth_from_colour * best->camera_from_part[size_t(io::JointId::torso)];
    t.m_frontal_head = depth_from_colour * best->camera_from_part[size_t(io::JointId::head)];
    if (reference == TransferReference::target_frontal) {
        t.m_reference_torso = t.m_frontal_torso;
        t.m_reference_head = t.m_frontal_head;
    }
    if (const auto face_mask = rig.mesh.masks.find("face"); face_mask != rig.mesh.masks.end()) {
        std::vector<size_t> face_vertices;
        for (size_t v = 0; v < face_mask->second.size() && v < rig.mesh.skin.size(); ++v)
            if (face_mask->second[v] >= 0.5f) face_vertices.push_back(v);
        const size_t stride = std::max<size_t>(1, face_vertices.size() / 400);
        for (size_t i = 0; i < face_vertices.size(); i += stride) {
            t.m_face_rest.emplace_back(rig.mesh.proxy.positions[face_vertices[i]]);
            t.m_face_weights.emplace_back(rig.mesh.skin[face_vertices[i]]);
        }
    }
    return t;
}

glm::dmat4 MotionTransfer::skinned_face_motion(const body::RigPose& pose) const {
    const auto joints = body::reference::joint_transforms(m_skeleton, pose);
    if (m_face_rest.size() < 3) return joints[size_t(io::JointId::head)];
    std::vector<glm::dvec3> moved(m_face_rest.size());
    for (size_t i = 0; i < m_face_rest.size(); ++i) {
        glm::dvec3 p(0.0);
        for (size_t j = 0; j < joints.size(); ++j) p += m_face_weights[i][int(j)] * apply(joints[j], m_face_rest[i]);
        moved[i] = p;
    }
    return eval::align_rigid(m_face_rest, moved);
}

glm::dmat4 MotionTransfer::part_motion(const glm::dmat4& delta, const glm::dmat4& reference, const glm::dvec3& joint) const {
    const glm::dvec3 target_pivot = apply(reference, joint);
    const glm::dvec3 source_pivot = apply(m_source_place, joint);
    const glm::dvec3 displacement = apply(delta, source_pivot) - source_pivot;
    return translation(target_pivot + displacement) * rotation_of(delta) * translation(-target_pivot) * reference;
}

TransferredPose MotionTransfer::next(const SourceMotion& source) {
    if (source.face_tracked && !m_head_reference_inverse) {
        m_head_reference_inverse = glm::inverse(source.head_to_camera);
        m_source_place = source.head_to_camera * m_face_inverse;
        if (m_reference == TransferReference::source_aligned) {
            m_reference_head = m_source_place;
            m_reference_torso = source.aligned_torso ? *source.aligned_torso : m_source_place;
        }
    }
    TransferredPose out;
    out.referenced = m_head_reference_inverse.has_value();
    if (source.face_tracked && m_head_reference_inverse) {
        m_last_head_delta = source.head_to_camera * *m_head_reference_inverse;
        m_last_expression = source.expression;
    }
    if (source.torso_from_rest && m_head_reference_inverse) m_last_torso_delta = *source.torso_from_rest;

    const glm::dmat4 torso_delta = m_toggles.torso ? m_last_torso_delta : glm::dmat4(1.0);
    out.torso_motion = part_motion(torso_delta, m_reference_torso, m_skeleton.rest_positions[size_t(io::JointId::torso)]);
    // The head carried by the torso, then turned as the source's head turns and moved by what the
    // source's head moved beyond its torso's motion (so a torso's error moves the head with it and
    // the chain can still reach it).
    const glm::dmat4 carried = out.torso_motion * glm::inverse(m_reference_torso) * m_reference_head;
    if (m_toggles.head) {
        const glm::dvec3 joint = m_skeleton.rest_positions[size_t(io::JointId::head)];
        const glm::dvec3 target_pivot = apply(m_reference_head, joint), carried_pivot = apply(carried, joint);
        const glm::dvec3 source_pivot = apply(m_source_place, joint);
        const glm::dvec3 beyond_torso = m_toggles.head_translation
                                            ? apply(m_last_head_delta, source_pivot) - apply(torso_delta, source_pivot)
                                            : glm::dvec3(0.0);
        out.head_motion = translation(carried_pivot + beyond_torso) * rotation_of(m_last_head_delta) * translation(-target_pivot) *
                          m_reference_head;
    } else {  // the head keeps its reference placement relative to the torso
        out.head_motion = carried;
    }
    glm::dmat4 goal = out.head_motion;
    body::PoseFit fitted = body::fit_pose(m_skeleton, out.torso_motion, goal);
    if (m_face_rest.size() >= 3) {
        auto turn_error_deg = [&](const glm::dmat4& face) {
            return glm::degrees(glm::length(body::rotation_vector(glm::dmat3(face) * glm::transpose(glm::dmat3(out.head_motion)))));
        };
        glm::dmat4 face = skinned_face_motion(fitted.pose);
        for (int round = 0; round < k_face_rounds && turn_error_deg(face) > k_face_tolerance_deg; ++round) {
            // Only the turn is corrected, about the head joint's goal: where the chain cannot reach
            // the head (a far jump of the source, an RGB-only depth), the face's translation is off
            // and correcting it too would twist the head to make up for it.
            const glm::dmat4 turn = rotation_of(out.head_motion) * glm::transpose(rotation_of(face));
            const glm::dvec3 pivot = apply(goal, m_skeleton.rest_positions[size_t(io::JointId::head)]);
            goal = translation(pivot) * turn * translation(-pivot) * goal;
            fitted = body::fit_pose(m_skeleton, out.torso_motion, goal);
            face = skinned_face_motion(fitted.pose);
        }
        out.face_turn_error_deg = turn_error_deg(face);
    }
    out.pose = fitted.pose;
    out.head_residual_m = fitted.head_residual_m;
    if (m_toggles.expression) out.pose.expression = m_last_expression;
    return out;
}

}  // namespace headon::reenact
