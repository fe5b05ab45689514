#include "compute/body/deform_reference.h"

#include <cmath>

namespace headon::body::reference {

namespace {

glm::dmat3 exp_so3(const glm::dvec3& w) {
    const double theta = glm::length(w);
    if (theta < 1e-12) return glm::dmat3(1.0);
    const glm::dvec3 k = w / theta;
    const glm::dmat3 K(0.0, k.z, -k.y, -k.z, 0.0, k.x, k.y, -k.x, 0.0);  // column-major [k]×
    return glm::dmat3(1.0) + std::sin(theta) * K + (1.0 - std::cos(theta)) * (K * K);
}

glm::dmat4 about(const glm::dvec3& rotation, const glm::dvec3& centre) {
    const glm::dmat3 r = exp_so3(rotation);
    glm::dmat4 m(r);
    m[3] = glm::dvec4(centre - r * centre, 1.0);
    return m;
}

}  // namespace

std::array<glm::dmat4, io::joint_count> joint_transforms(const io::Skeleton& skeleton, const RigPose& pose) {
    std::array<glm::dmat4, io::joint_count> g{};
    for (uint32_t j = 0; j < io::joint_count; ++j) {
        const int parent = io::joint_parents[j];
        const glm::dmat4 base = parent < 0 ? pose.root : g[size_t(parent)];
        g[j] = base * about(pose.rotations[j], skeleton.rest_positions[j]);
    }
    return g;
}

std::vector<double> morph_coefficients(const io::MorphTargets& morph, const RigPose& pose) {
    std::vector<double> c(morph.target_count(), 0.0);
    for (size_t t = 0; t < c.size() && t < pose.expression.size(); ++t)
        c[t] = pose.expression[t] - (t < morph.rest_weights.size() ? morph.rest_weights[t] : 0.0);
    return c;
}

Deformed deform(const std::vector<glm::vec3>& rest, const std::vector<glm::vec3>& rest_normals,
                const io::MorphTargets& morph, const io::SkinWeights& weights, const io::Skeleton& skeleton,
                const RigPose& pose) {
    Deformed out;
    out.positions.resize(rest.size());
    out.normals.resize(rest.size());
    std::vector<glm::dvec3> p(rest.begin(), rest.end());
    const std::vector<double> c = morph_coefficients(morph, pose);
    const size_t k_count = morph.vertices.size();
    for (size_t t = 0; t < c.size(); ++t)
        for (size_t k = 0; k < k_count; ++k) p[morph.vertices[k]] += c[t] * glm::dvec3(morph.deltas[t * k_count + k]);
    const auto g = joint_transforms(skeleton, pose);
    for (size_t v = 0; v < rest.size(); ++v) {
        const glm::dvec3 s(weights[v]);
        glm::dvec3 moved(0.0);
        glm::dmat3 blended(0.0);
        for (uint32_t j = 0; j < io::joint_count; ++j) {
            moved += s[j] * glm::dvec3(g[j] * glm::dvec4(p[v], 1.0));
            blended += s[j] * glm::dmat3(g[j]);
        }
        out.positions[v] = moved;
        const glm::dvec3 n = blended * glm::dvec3(rest_normals[v]);
        const double len = glm::length(n);
        out.normals[v] = len > 0 ? n / len : glm::dvec3(0.0);
    }
    return out;
}

}  // namespace headon::body::reference
