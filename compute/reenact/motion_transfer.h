#pragma once
// The source's tracked motion carried onto a target rig (paper §6.2, issue 12 item 1): expression
// weights copied, the head's and the torso's motions since the source's reference frame applied to
// the target's reference pose, and inverse kinematics (compute/body/pose_fit.h) turning the two part
// motions into the rig's torso, neck and head rotations.
//
// With ΔH(f) = H(f) H(s)⁻¹ (H: the tracked head_to_camera, s: the first frame the face was tracked)
// and ΔT(f) = T(f) (the torso tracker's camera_from_rest: its motion since the first frames it
// built its proxy from, which start at s; the rest while it builds), a part's motion is its reference placement P turned by ΔX's rotation about the target's
// joint c_t = P j and moved by the displacement of the source's corresponding point c_s:
//   M(f) = T(c_t + ΔX c_s − c_s) · R(ΔX) · T(−c_t) · P
// c_s = H(s) F⁻¹ j: the rig joint j, placed on the source by the face (F: rig.json
// stages.face_fit.model_to_proxy, the target's face model in proxy space). So the target turns as
// the source turns, about its own neck and torso, wherever each stands in its own video. The head
// is first carried by the torso's motion (M_torso P_torso⁻¹ P_head) and then moved only by what the
// source's head moved beyond its torso, ΔH c_s − ΔT c_s: the torso tracker errs by a few degrees
// about the camera (centimetres at the torso), and a head placed by ΔH alone then lay out of the
// chain's reach (actor 4 driven by 6: 58 mm when the torso's ICP took over at frame 20).
//
// The face follows the head motion, not only the head joint: linear blend skinning gives the face's
// vertices near the jaw and the neck's feathered band part of the neck's motion, so with the head
// joint at M_head the rendered face turned by ~78 % of the wanted angle (actor 1 driven by actor 2:
// the re-tracked output 4° short at 18° of turn). So the head joint's goal is corrected until the
// rigid motion of the face's skinned vertices (rig mask "face", a subsample, rest expression) is
// M_head's rotation: X ← T(p) R(M_head) R(E(X))ᵀ T(−p) X, E(X) the vertices' best rigid fit after
// inverse kinematics to X, p the head joint under X, until the face is within 0.02° (at most 8
// rounds; 1–3 on the calibrated rigs). The rotation only: where the chain cannot reach the head the
// face's position is off, and correcting it too twisted the head (an RGB-only source: 30° jumps).
//
// References (where the target stands when the source is at its reference frame):
//   target_frontal   the rig keyframe of the face fit's frontal frame (rig.json stages.face_fit.
//                    frontal_frame): the target as its own video shows it facing the camera; the
//                    default for cross-reenactment.
//   source_aligned   the target's face placed on the source's head at s, P_head = H(s) F⁻¹ (then
//                    c_t = c_s and M = ΔX P), and its torso where SourceMotion::aligned_torso puts it
//                    at s (body_alignment.h), else carried with the head: the paper's
//                    self-reenactment set-up (Fig. 12: "we rigidly align the reference target actor
//                    body to the reference frame of the source actor").
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "compute/body/deform_reference.h"
#include "engine/io/rig_bundle.h"
#include "engine/util/result.h"

namespace headon::reenact {

enum class TransferReference { target_frontal, source_aligned };

// What is carried over; off: the target keeps its reference for that part.
struct TransferToggles {
    bool torso = true;
    bool head = true;        // off: the head rides on the torso
    // Off: the head turns but does not move beyond where the torso carries it. For RGB-only
    // sources, whose head distance rests on the mean face's size and jumps by centimetres
    // (real video d12: 4 cm in one frame), which put the head beyond the chain's reach.
    bool head_translation = true;
    bool expression = true;  // off: the rig's rest weights
};

// One frame of the source as the transfer needs it.
struct SourceMotion {
    bool face_tracked = false;
    glm::dmat4 head_to_camera{1.0};             // the face model → the source camera
    std::optional<glm::dmat4> torso_from_rest;  // the torso tracker's motion, when it has one this frame
    std::vector<double> expression;             // the model's expression weights
    // source_aligned: the target's torso part placed on the source (proxy → camera) at this frame;
    // read at the reference frame s only.
    std::optional<glm::dmat4> aligned_torso;
};

struct TransferredPose {
    body::RigPose pose;                    // joint rotations, root, expression (empty: rest)
    glm::dmat4 torso_motion{1.0}, head_motion{1.0};  // the part motions given to the inverse kinematics
    double head_residual_m = 0;            // what the chain could not reach (pose_fit.h)
    double face_turn_error_deg = 0;        // the skinned face's rotation against the head motion's, after the correction
    bool referenced = false;               // false until the source's face was first tracked
};

class MotionTransfer {
public:
    // Errors name rig.json: no stages.face_fit (model_to_proxy, frontal_frame), a non-rigid matrix,
    // no keyframes.
    static Result<MotionTransfer> create(const io::RigBundle& rig, TransferReference reference,
                                         const TransferToggles& toggles = {});

    // The target's pose for the next source frame. A lost face keeps the last head and torso motion
    // (the expression too); before the face is first tracked the target stands at its reference.
    TransferredPose next(const SourceMotion& source);

    TransferReference reference() const { return m_reference; }
    bool referenced() const { return m_head_reference_inverse.has_value(); }
    // The rig's frontal keyframe carried rigidly so that its head lands on `head_to_camera`: where
    // its torso part then is (proxy → camera), the start of body_alignment.h.
    glm::dmat4 frontal_torso_on(const glm::dmat4& head_to_camera) const {
        return head_to_camera * m_face_inverse * glm::inverse(m_frontal_head) * m_frontal_torso;
    }
    const glm::dmat4& frontal_torso() const { return m_frontal_torso; }
    // E above: the best rigid motion (proxy → depth camera) of the face's skinned vertices at a pose,
    // where the rendered face is; the head joint's G_head for a rig without a face mask.
    glm::dmat4 skinned_face_motion(const body::RigPose& pose) const;

private:
    MotionTransfer() = default;
    glm::dmat4 part_motion(const glm::dmat4& delta, const glm::dmat4& reference, const glm::dvec3& joint) const;


    io::Skeleton m_skeleton;
    TransferReference m_reference = TransferReference::target_frontal;
    TransferToggles m_toggles;
    glm::dmat4 m_face_inverse{1.0};       // F⁻¹
    glm::dmat4 m_frontal_torso{1.0}, m_frontal_head{1.0};  // the frontal keyframe's parts (proxy → depth camera)
    // Set at the source's reference frame s.
    std::optional<glm::dmat4> m_head_reference_inverse;  // H(s)⁻¹
    glm::dmat4 m_reference_torso{1.0}, m_reference_head{1.0};  // P_torso, P_head
    glm::dmat4 m_source_place{1.0};                            // H(s) F⁻¹: where rig points sit on the source at s
    glm::dmat4 m_last_head_delta{1.0}, m_last_torso_delta{1.0};
    std::vector<double> m_last_expression;
    std::vector<glm::dvec3> m_face_rest;    // face vertices for the correction above (proxy space)
    std::vector<glm::dvec3> m_face_weights;  // their skin weights (torso, neck, head)
};

}  // namespace headon::reenact
