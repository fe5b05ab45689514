#include "compute/body/pose_fit.h"

#include <cmath>
#include <numbers>

#include <glm/gtc/quaternion.hpp>

namespace headon::body {

namespace {

glm::dmat3 cross_matrix(const glm::dvec3& v) { return glm::dmat3(0.0, v.z, -v.y, -v.z, 0.0, v.x, v.y, -v.x, 0.0); }

// SO(3)'s left Jacobian: exp(δ + ε) ≈ exp(J_l(δ) ε) · exp(δ).
glm::dmat3 left_jacobian(const glm::dvec3& delta) {
    const double theta = glm::length(delta);
    const glm::dmat3 k = cross_matrix(delta);
    if (theta < 1e-8) return glm::dmat3(1.0) + 0.5 * k;  // the series' first terms
    const double t2 = theta * theta;
    return glm::dmat3(1.0) + ((1.0 - std::cos(theta)) / t2) * k + ((theta - std::sin(theta)) / (t2 * theta)) * (k * k);
}

// A vector perpendicular to v (v ≠ 0).
glm::dvec3 perpendicular(const glm::dvec3& v) {
    const glm::dvec3 a = std::abs(v.x) < 0.9 * glm::length(v) ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    return glm::normalize(glm::cross(v, a));
}

// The smallest rotation turning the direction of u into that of v, as axis-angle: among all
// rotations aiming the bone at v it is the nearest to no change, i.e. the λ → 0 answer.
glm::dvec3 aim(const glm::dvec3& u, const glm::dvec3& v) {
    if (glm::length(v) < 1e-15 || glm::length(u) < 1e-15) return glm::dvec3(0.0);
    const glm::dvec3 axis = glm::cross(u, v);
    const double s = glm::length(axis), c = glm::dot(u, v);
    const double angle = std::atan2(s, c);
    if (s > 1e-12 * glm::length(u) * glm::length(v)) return axis / s * angle;
    return c > 0 ? glm::dvec3(0.0) : perpendicular(u) * std::numbers::pi;  // opposite: any axis ⊥ u
}

}  // namespace

glm::dmat3 rotation_from_vector(const glm::dvec3& axis_angle) {
    const double theta = glm::length(axis_angle);
    if (theta == 0.0) return glm::dmat3(1.0);
    return glm::mat3_cast(glm::angleAxis(theta, axis_angle / theta));
}

glm::dvec3 rotation_vector(const glm::dmat3& rotation) {
    glm::dquat q = glm::quat_cast(rotation);
    if (q.w < 0) q = -q;  // the same rotation; this sign gives the angle in [0, π]
    const glm::dvec3 v(q.x, q.y, q.z);
    const double s = glm::length(v);
    if (s == 0.0) return glm::dvec3(0.0);
    return v / s * (2.0 * std::atan2(s, q.w));
}

PoseFit fit_pose(const io::Skeleton& skeleton, const glm::dmat4& torso_motion, const glm::dmat4& head_motion,
                 const PoseFitOptions& options) {
    const glm::dvec3 c_torso = skeleton.rest_positions[size_t(io::JointId::torso)];
    const glm::dvec3 c_neck = skeleton.rest_positions[size_t(io::JointId::neck)];
    const glm::dvec3 c_head = skeleton.rest_positions[size_t(io::JointId::head)];
    PoseFit fit;
    RigPose& pose = fit.pose;

    // Torso: G_torso = T(t) · T(c) R T(−c) = [R | t + c − R c] equals [R | m] for t = m − c + R c.
    const glm::dvec3 r_torso = rotation_vector(glm::dmat3(torso_motion));
    const glm::dmat3 rot_torso = rotation_from_vector(r_torso);
    const glm::dvec3 m(torso_motion[3]);
    pose.rotations[size_t(io::JointId::torso)] = r_torso;
    pose.root = glm::dmat4(1.0);
    pose.root[3] = glm::dvec4(m - c_torso + rot_torso * c_torso, 1.0);

    // Head relative to the torso. L_neck L_head = [R_rel | R_neck d + c_neck − R_rel c_head] with
    // d = c_head − c_neck, so in the torso's frame the head translation is reached when R_neck d = v.
    const glm::dmat3 relative = glm::transpose(rot_torso) * glm::dmat3(head_motion);
    const glm::dmat3 rot_relative = rotation_from_vector(rotation_vector(relative));
    const glm::dmat3 rot_half = rotation_from_vector(0.5 * rotation_vector(relative));
    const glm::dvec3 d = c_head - c_neck;
    const glm::dvec3 wanted(head_motion[3]);
    const glm::dvec3 v = glm::transpose(rot_torso) * (wanted - m) - c_neck + rot_relative * c_head;

    // R_neck = exp(δ) R_half; residual (exp(δ) u − v, √λ δ) with u = R_half d.
    const glm::dvec3 u = rot_half * d;
    const double lambda = options.twist_weight * glm::dot(d, d);
    const auto cost = [&](const glm::dvec3& delta) {
        const glm::dvec3 r = rotation_from_vector(delta) * u - v;
        return glm::dot(r, r) + lambda * glm::dot(delta, delta);
    };
    // A zero-length bone: the head position does not depend on the neck, keep the even split.
    glm::dvec3 delta = glm::length(d) > 1e-12 ? aim(u, v) : glm::dvec3(0.0);
    if (lambda > 0) {  // (λ = 0: the aim is the answer)
        double current = cost(delta);
        for (fit.iterations = 0; fit.iterations < options.max_iterations; ++fit.iterations) {
            const glm::dvec3 moved = rotation_from_vector(delta) * u;
            const glm::dmat3 j = -cross_matrix(moved) * left_jacobian(delta);  // ∂(exp(δ) u)/∂δ
            const glm::dmat3 normal = glm::transpose(j) * j + glm::dmat3(lambda);
            const glm::dvec3 gradient = glm::transpose(j) * (moved - v) + lambda * delta;
            glm::dvec3 step = -(glm::inverse(normal) * gradient);
            // Halve until the cost does not rise (Gauss–Newton's linearisation can overshoot).
            double next = cost(delta + step);
            for (int halving = 0; next > current && halving < 40; ++halving) next = cost(delta + (step *= 0.5));
            if (next > current) break;
            delta += step;
            current = next;
            if (glm::length(step) < 1e-13) break;
        }
    }
    const glm::dmat3 rot_neck = rotation_from_vector(delta) * rot_half;
    pose.rotations[size_t(io::JointId::neck)] = rotation_vector(rot_neck);
    pose.rotations[size_t(io::JointId::head)] = rotation_vector(glm::transpose(rot_neck) * rot_relative);

    const auto g = reference::joint_transforms(skeleton, pose);
    fit.head_residual_m = glm::length(glm::dvec3(g[size_t(io::JointId::head)][3]) - wanted);
    return fit;
}

}  // namespace headon::body
