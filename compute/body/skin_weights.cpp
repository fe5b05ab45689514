#include "compute/body/skin_weights.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace headon::body {

namespace {

using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;

// The 1-ring of every vertex, from OpenMesh's halfedge structure.
struct Rings {
    std::vector<uint32_t> offsets, neighbours;  // CSR
    uint32_t refused = 0;
};

Rings one_rings(const io::TriangleMesh& proxy) {
    Mesh mesh;
    std::vector<Mesh::VertexHandle> handles;
    handles.reserve(proxy.positions.size());
    for (const glm::vec3& p : proxy.positions) handles.push_back(mesh.add_vertex({p.x, p.y, p.z}));
    Rings rings;
    for (const glm::uvec3& t : proxy.triangles)
        if (!mesh.add_face(handles[t.x], handles[t.y], handles[t.z]).is_valid()) ++rings.refused;
    rings.offsets.push_back(0);
    for (const Mesh::VertexHandle v : handles) {
        for (auto n = mesh.cvv_iter(v); n.is_valid(); ++n) rings.neighbours.push_back(uint32_t(n->idx()));
        rings.offsets.push_back(uint32_t(rings.neighbours.size()));
    }
    return rings;
}

// One round of 1-ring filtering: each value becomes the mean over the vertex and its neighbours.
template <class T>
void filter_once(const Rings& rings, std::vector<T>& values) {
    std::vector<T> next(values.size());
    for (size_t v = 0; v < values.size(); ++v) {
        T sum = values[v];
        for (uint32_t k = rings.offsets[v]; k < rings.offsets[v + 1]; ++k) sum += values[rings.neighbours[k]];
        next[v] = sum / float(rings.offsets[v + 1] - rings.offsets[v] + 1);
    }
    values.swap(next);
}

}  // namespace

double bone_distance(const io::Skeleton& skeleton, uint32_t bone, const glm::dvec3& point) {
    const auto& j = skeleton.rest_positions;
    const glm::dvec3 torso = j[size_t(io::JointId::torso)], neck = j[size_t(io::JointId::neck)],
                     head = j[size_t(io::JointId::head)];
    auto segment = [&](glm::dvec3 a, glm::dvec3 b, double t_min, double t_max) {
        const glm::dvec3 d = b - a;
        const double t = std::clamp(glm::dot(point - a, d) / glm::dot(d, d), t_min, t_max);
        return glm::length(point - (a + t * d));
    };
    const double inf = std::numeric_limits<double>::infinity();
    switch (bone) {
        case 0: return segment(torso, neck, -inf, 1.0);  // the torso and everything below it
        case 1: return segment(neck, head, 0.0, 1.0);
        default: return segment(head, head + (head - neck), 0.0, inf);  // up through the skull
    }
}

Result<Skinning> compute_skin_weights(const io::TriangleMesh& proxy, const io::Skeleton& skeleton,
                                      const SkinningParams& params) {
    if (proxy.positions.empty() || proxy.triangles.empty()) return make_error("skinning: the proxy is empty");
    const auto& j = skeleton.rest_positions;
    if (glm::length(j[0] - j[1]) < 1e-3 || glm::length(j[1] - j[2]) < 1e-3)
        return make_error("skinning: two joints of the skeleton coincide");
    const size_t n = proxy.positions.size();
    const Rings rings = one_rings(proxy);

    // The heat term and the nearest bones.
    std::vector<double> heat(n);
    std::vector<uint8_t> nearest(n);
    for (size_t v = 0; v < n; ++v) {
        double best = std::numeric_limits<double>::infinity();
        for (uint32_t b = 0; b < io::joint_count; ++b) {
            const double d = bone_distance(skeleton, b, glm::dvec3(proxy.positions[v]));
            if (d < best) best = d, nearest[v] = uint8_t(b);
        }
        heat[v] = params.heat_scale / std::max(best * best, 1e-8);
    }
    // (L + H) as CSR off-diagonals and a diagonal. The Laplacian's edge weight is 1 / h², h the mean
    // edge length: marching cubes leaves slivers whose 1 / length² would make the system too stiff
    // for conjugate gradients, and the proxy's edges are near-uniform otherwise (one voxel).
    double edge_sum = 0;
    for (size_t v = 0; v < n; ++v)
        for (uint32_t k = rings.offsets[v]; k < rings.offsets[v + 1]; ++k)
            edge_sum += glm::length(glm::dvec3(proxy.positions[v]) - glm::dvec3(proxy.positions[rings.neighbours[k]]));
    const double mean_edge = rings.neighbours.empty() ? 1.0 : edge_sum / double(rings.neighbours.size());
    const double a = 1.0 / std::max(mean_edge * mean_edge, 1e-12);
    std::vector<double> off(rings.neighbours.size(), -a), diagonal(heat);
    for (size_t v = 0; v < n; ++v) diagonal[v] += a * double(rings.offsets[v + 1] - rings.offsets[v]);
    auto apply = [&](const std::vector<double>& x, std::vector<double>& y) {
        for (size_t v = 0; v < n; ++v) {
            double s = diagonal[v] * x[v];
            for (uint32_t k = rings.offsets[v]; k < rings.offsets[v + 1]; ++k) s += off[k] * x[rings.neighbours[k]];
            y[v] = s;
        }
    };

    Skinning out;
    out.refused_triangles = rings.refused;
    std::array<std::vector<float>, io::joint_count> w;
    for (uint32_t b = 0; b < io::joint_count; ++b) {
        // Jacobi-preconditioned conjugate gradients, started from the nearest-bone indicator.
        std::vector<double> rhs(n), x(n), r(n), z(n), p(n), ap(n);
        double rhs_norm = 0;
        for (size_t v = 0; v < n; ++v) {
            rhs[v] = nearest[v] == b ? heat[v] : 0.0;
            x[v] = nearest[v] == b ? 1.0 : 0.0;
            rhs_norm += rhs[v] * rhs[v];
        }
        rhs_norm = std::sqrt(rhs_norm);
        apply(x, ap);
        double rz = 0;
        for (size_t v = 0; v < n; ++v) r[v] = rhs[v] - ap[v], z[v] = r[v] / diagonal[v], p[v] = z[v], rz += r[v] * z[v];
        uint32_t it = 0;
        for (; it < params.max_iterations; ++it) {
            double rr = 0;
            for (size_t v = 0; v < n; ++v) rr += r[v] * r[v];
            if (std::sqrt(rr) <= params.tolerance * std::max(rhs_norm, 1e-30)) break;
            apply(p, ap);
            double pap = 0;
            for (size_t v = 0; v < n; ++v) pap += p[v] * ap[v];
            const double alpha = rz / pap;
            double rz_next = 0;
            for (size_t v = 0; v < n; ++v) {
                x[v] += alpha * p[v];
                r[v] -= alpha * ap[v];
                z[v] = r[v] / diagonal[v];
                rz_next += r[v] * z[v];
            }
            const double beta = rz_next / rz;
            rz = rz_next;
            for (size_t v = 0; v < n; ++v) p[v] = z[v] + beta * p[v];
        }
        if (it == params.max_iterations)
            return make_error("skinning: the heat diffusion of bone '" + std::string(io::joint_names[b]) +
                              "' did not converge in " + std::to_string(it) + " iterations");
        out.iterations = std::max(out.iterations, it);
        w[b].assign(x.begin(), x.end());
    }

    out.weights.resize(n);
    for (size_t v = 0; v < n; ++v) out.weights[v] = glm::vec3(w[0][v], w[1][v], w[2][v]);
    for (uint32_t round = 0; round < params.smoothing_rounds; ++round) filter_once(rings, out.weights);
    for (glm::vec3& weight : out.weights) {
        weight = glm::max(weight, glm::vec3(0.0f));
        const float sum = weight.x + weight.y + weight.z;
        weight = sum > 0 ? weight / sum : glm::vec3(1.0f, 0.0f, 0.0f);
    }

    std::vector<glm::vec3> parts(n);
    for (size_t v = 0; v < n; ++v) {
        const glm::vec3 weight = out.weights[v];
        const int part = weight.x >= weight.y && weight.x >= weight.z ? 0 : (weight.y >= weight.z ? 1 : 2);
        parts[v] = glm::vec3(0.0f);
        parts[v][part] = 1.0f;
    }
    for (uint32_t round = 0; round < params.mask_feather_rounds; ++round) filter_once(rings, parts);
    for (const char* name : {"body", "neck", "head"}) out.masks[name].resize(n);
    for (size_t v = 0; v < n; ++v) {
        out.masks["body"][v] = parts[v].x;
        out.masks["neck"][v] = parts[v].y;
        out.masks["head"][v] = parts[v].z;
    }
    return out;
}

}  // namespace headon::body
