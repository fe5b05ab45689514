#include "compute/eval/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/ext/matrix_double3x3.hpp>
#include <glm/ext/vector_double3.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <opencv2/core.hpp>

#include "engine/util/rotation.h"

namespace headon::eval {
glm::dmat4 align_rigid(const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to) {
    const size_t n = std::min(from.size(), to.size());
    if (n == 0) return glm::dmat4(1.0);
    glm::dvec3 from_mean(0), to_mean(0);
    for (size_t i = 0; i < n; ++i) {
        from_mean += from[i];
        to_mean += to[i];
    }
    from_mean /= double(n);
    to_mean /= double(n);

    // Cross-covariance H = Σ (from_i − mean)(to_i − mean)ᵀ; with H = U S Vᵀ the best rotation is
    // V diag(1, 1, det(V Uᵀ)) Uᵀ (the diag term keeps it a rotation, never a reflection).
    cv::Matx33d h = cv::Matx33d::zeros();
    for (size_t i = 0; i < n; ++i) {
        const glm::dvec3 a = from[i] - from_mean, b = to[i] - to_mean;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) h(r, c) += a[r] * b[c];
    }
    cv::Matx31d w;
    cv::Matx33d u, vt;
    cv::SVD::compute(h, w, u, vt, cv::SVD::FULL_UV);
    const cv::Matx33d v = vt.t();
    cv::Matx33d d = cv::Matx33d::eye();
    d(2, 2) = cv::determinant(v * u.t()) < 0 ? -1.0 : 1.0;
    const cv::Matx33d rot = v * d * u.t();

    glm::dmat4 m(1.0);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m[c][r] = rot(r, c);
    m[3] = glm::dvec4(to_mean - glm::dmat3(m) * from_mean, 1.0);
    return m;
}

TrajectoryErrors evaluate_trajectory(const std::vector<glm::dmat4>& estimated,
                                     const std::vector<glm::dmat4>& groundtruth) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    TrajectoryErrors errors;
    const size_t n = std::min(estimated.size(), groundtruth.size());
    errors.frames = int(n);
    errors.ate_rmse_m = errors.unaligned_rmse_m = errors.rpe_trans_m = errors.rpe_rot_deg = nan;
    if (n == 0) return errors;

    std::vector<glm::dvec3> est_positions(n), gt_positions(n);
    for (size_t i = 0; i < n; ++i) {
        est_positions[i] = glm::dvec3(estimated[i][3]);
        gt_positions[i] = glm::dvec3(groundtruth[i][3]);
    }
    const glm::dmat4 alignment = align_rigid(est_positions, gt_positions);
    double ate_sum = 0, unaligned_sum = 0;
    for (size_t i = 0; i < n; ++i) {
        const glm::dvec3 aligned = glm::dvec3(alignment * glm::dvec4(est_positions[i], 1.0));
        const glm::dvec3 diff = aligned - gt_positions[i];
        ate_sum += glm::dot(diff, diff);
        const glm::dvec3 raw = est_positions[i] - gt_positions[i];
        unaligned_sum += glm::dot(raw, raw);
    }
    errors.ate_rmse_m = std::sqrt(ate_sum / double(n));
    errors.unaligned_rmse_m = std::sqrt(unaligned_sum / double(n));
    if (n < 2) return errors;

    // A general inverse, not [Rᵀ | −Rᵀt]: real ground truth is not exactly rigid (7-Scenes rotations
    // are orthonormal only to ~1e-4), and the true inverse cancels that slowly varying error between
    // neighbouring frames where Rᵀ would turn it into a per-frame error. It is also what the TUM
    // tools (numpy.linalg.inv) and the Open3D peer script do, so the numbers agree with theirs.
    double trans_sum = 0, rot_sum = 0;
    for (size_t i = 0; i + 1 < n; ++i) {
        const glm::dmat4 gt_step = glm::inverse(groundtruth[i]) * groundtruth[i + 1];
        const glm::dmat4 est_step = glm::inverse(estimated[i]) * estimated[i + 1];
        const glm::dmat4 e = glm::inverse(gt_step) * est_step;
        const glm::dvec3 t(e[3]);
        trans_sum += glm::dot(t, t);
        const double angle = rotation_angle_rad(glm::dmat3(e));
        rot_sum += angle * angle;
    }
    const double pairs = double(n - 1);
    errors.rpe_trans_m = std::sqrt(trans_sum / pairs);
    errors.rpe_rot_deg = std::sqrt(rot_sum / pairs) * 180.0 / std::numbers::pi;
    return errors;
}

}  // namespace headon::eval
