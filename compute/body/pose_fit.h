#pragma once
// Inverse kinematics of the rig's chain torso → neck → head (deform_reference.h): the body::RigPose
// that moves the torso part and the head part where they are wanted. Ground-truth rendering
// (compute/vbr/groundtruth_params.h) and, later, reenactment give the parts' rigid motions (proxy
// space → proxy space: where the part's rest geometry should go); the renderer needs joint rotations.
//
//   torso: r_torso = log(R(M_torso)), root = T(t) with t chosen so that G_torso = M_torso exactly.
//   head:  R_neck · R_head = R(M_torso)ᵀ R(M_head) exactly, so G_head has the wanted rotation; the
//          neck rotation R_neck = exp(δ) · R_half (R_half: half the relative rotation, the even split)
//          minimises  |t(G_head) − t(M_head)|² + λ |δ|²  by Gauss–Newton.
//
// Why it needs a regulariser: the head joint's position depends on R_neck only through R_neck · d
// (d = head joint − neck joint), which fixes two of its three degrees of freedom; the twist about d
// is invisible to it. λ = twist_weight · |d|² decides that twist (toward the even split) and nothing
// else: at the default 1e-6 its pull on a reachable head position is ≈ twist_weight · |d| · the
// neck's angle from the even split (0.09 µm per radian for a 9 cm bone), while the normal equations
// stay positive definite (condition ≈ 1e6, harmless in double). Head position comes first because the face is what the viewer watches;
// a larger weight trades head position for a neck closer to the even split.
#include <glm/glm.hpp>

#include "compute/body/deform_reference.h"
#include "engine/io/rig_types.h"

namespace headon::body {

// Axis-angle ↔ rotation matrix (the rig's convention: L_j = T(c) exp([r]×) T(−c)).
glm::dmat3 rotation_from_vector(const glm::dvec3& axis_angle);
// The axis-angle of a rotation matrix, angle in [0, π] (a non-orthonormal input is read through its
// nearest quaternion).
glm::dvec3 rotation_vector(const glm::dmat3& rotation);

struct PoseFitOptions {
    double twist_weight = 1e-6;  // λ / |d|², see above
    int max_iterations = 20;     // Gauss–Newton steps (it starts at the λ → 0 answer: 1–3 suffice)
};

struct PoseFit {
    RigPose pose;              // rotations and root; expression left empty
    double head_residual_m = 0;  // |t(G_head) − t(M_head)|: 0 when the chain can reach the head motion
    int iterations = 0;
};

// `torso_motion` and `head_motion` are rigid (proxy space → proxy space). G_torso equals
// torso_motion and G_head's rotation equals head_motion's to rounding; the head translation is the
// least-squares one above.
PoseFit fit_pose(const io::Skeleton& skeleton, const glm::dmat4& torso_motion, const glm::dmat4& head_motion,
                 const PoseFitOptions& options = {});

}  // namespace headon::body
