#include "compute/facetrack/track_reference.h"

#include <cmath>

#include "compute/facetrack/photometric_model.h"

namespace headon::facetrack::reference {

std::vector<facefit::reference::Constraint> projective_correspondences(
    const glm::dmat4& pose, std::span<const glm::dvec3> positions, std::span<const glm::dvec3> normals,
    std::span<const uint32_t> constraint_vertices, uint32_t dense_count,
    std::span<const facefit::reference::Constraint> landmarks, std::span<const glm::dvec4> surface,
    const Intrinsics& camera, const ProjectiveRule& rule) {
    std::vector<facefit::reference::Constraint> out;
    for (uint32_t i = 0; i < dense_count; ++i) {
        const uint32_t v = constraint_vertices[i];
        const glm::dvec3 p(pose * glm::dvec4(positions[v], 1.0));
        const glm::dvec3 n = glm::normalize(glm::dmat3(pose) * normals[v]);
        facefit::reference::Constraint c{p, 0.0, n, 0.0};
        const double u = camera.fx * p.x / p.z + camera.cx, w = camera.fy * p.y / p.z + camera.cy;
        const int x = int(std::floor(u)), y = int(std::floor(w));
        const bool facing = p.z > 0 && -glm::dot(n, glm::normalize(p)) >= rule.min_facing_cos;
        if (facing && x >= 0 && y >= 0 && x < camera.width && y < camera.height) {
            const glm::dvec4 record = surface[size_t(y) * size_t(camera.width) + size_t(x)];
            if (record.x > 0) {
                const double z = record.x;
                const glm::dvec3 q(((x + 0.5 - camera.cx) / camera.fx) * z, ((y + 0.5 - camera.cy) / camera.fy) * z, z);
                const glm::dvec3 nq(record.y, record.z, record.w);
                const double d2 = glm::dot(q - p, q - p);
                if (d2 <= rule.max_distance_m * rule.max_distance_m && glm::dot(nq, n) >= rule.min_normal_cos) {
                    const double s = rule.robust_scale_m;
                    const double robust = s > 0 ? 1.0 / (1.0 + d2 / (s * s)) : 1.0;
                    c = {q, rule.point_weight * robust, nq, rule.plane_weight * robust};
                }
            }
        }
        out.push_back(c);
    }
    out.insert(out.end(), landmarks.begin(), landmarks.end());
    return out;
}

std::vector<facefit::reference::Constraint> landmark_2d_constraints(
    const glm::dmat4& pose, std::span<const glm::dvec3> positions, std::span<const uint32_t> constraint_vertices,
    uint32_t first_vertex, std::span<const Landmark2d> landmarks, const Intrinsics& camera, double robust_scale_px,
    double min_depth_m) {
    std::vector<facefit::reference::Constraint> out;
    for (size_t i = 0; i < landmarks.size(); ++i) {
        const Landmark2d& l = landmarks[i];
        const glm::dvec3 p(pose * glm::dvec4(positions[constraint_vertices[first_vertex + i]], 1.0));
        facefit::reference::Constraint c{glm::dvec3(0.0), 0.0, glm::dvec3(0.0), 0.0};
        if (l.weight > 0 && p.z >= min_depth_m) {
            const glm::dvec3 d = glm::normalize(glm::dvec3((l.pixel.x - camera.cx) / camera.fx, (l.pixel.y - camera.cy) / camera.fy, 1.0));
            const glm::dvec2 error(camera.fx * p.x / p.z + camera.cx - l.pixel.x, camera.fy * p.y / p.z + camera.cy - l.pixel.y);
            double e2 = glm::dot(error, error);
            glm::dvec3 n = d;
            if (l.contour) {
                const double e = glm::dot(error, glm::dvec2(-l.tangent.y, l.tangent.x));
                e2 = e * e;
                n = glm::normalize(glm::cross(d, glm::dvec3(l.tangent.x / camera.fx, l.tangent.y / camera.fy, 0.0)));
            }
            const double s = robust_scale_px;
            const double robust = s > 0 ? 1.0 / (1.0 + e2 / (s * s)) : 1.0;
            const double w = l.weight * robust * camera.fx * camera.fy / (p.z * p.z);
            c.normal = n;
            if (l.contour) {
                c.plane_weight = w;
            } else {
                c.point_weight = w;
                c.plane_weight = -w;
            }
        }
        out.push_back(c);
    }
    return out;
}

std::vector<facefit::reference::Constraint> photometric_constraints(
    const glm::dmat4& pose, std::span<const glm::dvec3> positions, std::span<const uint32_t> constraint_vertices,
    uint32_t first_vertex, std::span<const glm::dvec4> appearance, const std::vector<glm::vec4>& frame_records,
    const Intrinsics& camera, const PhotometricRule& rule) {
    const PhotometricFrame frame{camera.width, camera.height, frame_records};
    std::vector<facefit::reference::Constraint> out(3 * appearance.size(), {glm::dvec3(0.0), 0.0, glm::dvec3(0.0), 0.0});
    for (size_t i = 0; i < appearance.size(); ++i) {
        const glm::dvec3 p(pose * glm::dvec4(positions[constraint_vertices[first_vertex + 3 * i]], 1.0));
        const glm::dvec4 a = appearance[i];
        if (!(a.w > 0) || p.z < 0.05) continue;
        const PhotometricSample s =
            sample_photometric(frame, {camera.fx * p.x / p.z + camera.cx, camera.fy * p.y / p.z + camera.cy});
        if (!s.inside) continue;
        const glm::dvec3 du(camera.fx / p.z, 0.0, -camera.fx * p.x / (p.z * p.z));
        const glm::dvec3 dv(0.0, camera.fy / p.z, -camera.fy * p.y / (p.z * p.z));
        for (int c = 0; c < 3; ++c) {
            const double r = a[c] - s.colour[c];
            const glm::dvec3 n = -(s.gx[c] * du + s.gy[c] * dv);
            const double nn = glm::dot(n, n);
            if (nn < rule.min_gradient * rule.min_gradient) continue;
            const double robust = rule.robust_scale > 0 ? 1.0 / (1.0 + r * r / (rule.robust_scale * rule.robust_scale)) : 1.0;
            const double w = a.w * rule.weight * robust;
            out[3 * i + size_t(c)] = {p - (r / nn) * n, 0.0, n / std::sqrt(nn), w * nn};
        }
    }
    return out;
}

}  // namespace headon::facetrack::reference
