#pragma once
// The rig's deformation on the CPU, in double: the specification of glsl/body/morph.comp and
// skin.comp (deform_passes.h) and their conformance reference.
//   p = rest + Σ_t (w_t − rest_t) Δ_t                          (io::MorphTargets, sparse)
//   p' = Σ_j s_j G_j p,   n' = normalize(Σ_j s_j R(G_j) n)      (s = io::SkinWeights)
//   G_torso = root · L_torso,  G_neck = G_torso · L_neck,  G_head = G_neck · L_head,
//   L_j = T(c_j) · exp([r_j]×) · T(−c_j)   (r_j axis-angle in the rest frame's axes, c_j rest position)
#include <array>
#include <vector>

#include <glm/glm.hpp>

#include "engine/io/rig_types.h"

namespace headon::body {

struct RigPose {
    std::array<glm::dvec3, io::joint_count> rotations{};  // torso, neck, head: axis-angle, radians
    glm::dmat4 root{1.0};                                  // the torso's rigid motion, applied last
    std::vector<double> expression;  // target_count weights; empty = the rest weights (no change)
};

namespace reference {

// G_torso, G_neck, G_head.
std::array<glm::dmat4, io::joint_count> joint_transforms(const io::Skeleton& skeleton, const RigPose& pose);

// The morph coefficients w_t − rest_t (zero where the pose gives no weights).
std::vector<double> morph_coefficients(const io::MorphTargets& morph, const RigPose& pose);

struct Deformed {
    std::vector<glm::dvec3> positions, normals;
};
Deformed deform(const std::vector<glm::vec3>& rest, const std::vector<glm::vec3>& rest_normals,
                const io::MorphTargets& morph, const io::SkinWeights& weights, const io::Skeleton& skeleton,
                const RigPose& pose);

}  // namespace reference
}  // namespace headon::body
