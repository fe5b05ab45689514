#include "compute/icp/icp_conformance.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>

#include "common/photometric_record.h"
#include "compute/common/gpu_run.h"
#include "compute/depth/depth_reference.h"
#include "compute/icp/icp_passes.h"
#include "compute/icp/icp_reference.h"
#include "engine/util/rotation.h"

namespace headon::icp {

namespace {

using conformance::Check;
using conformance::ErrorStats;
using depth::reference::FramePyramid;

// Tolerances. Sums, relative to the largest entry of each group (JᵀJ, Jᵀr): every reduce
// invocation adds its ~600 pixels' rows in float (640×480 / 512 invocations), the subgroup adds 8
// of those (3 roundings), and the host sums the rows in double; that bounds the error by ≈ 600 u
// = 4e-5 of Σ|terms|. For JᵀJ, Σ|terms| of any entry is at most the largest diagonal entry
// (Cauchy–Schwarz), so 4e-5 holds as is. Jᵀr's terms cancel (it goes to 0 as the pose converges),
// so relative to its largest entry the same rounding grows by Σ|J r| / max|Jᵀr|, which the check
// cannot see: 2e-3 allows a ratio of 50. A correspondence whose distance or angle test falls the
// other way in float moves the count by 1/N (≈ 4e-6 here) and the sums by its own share.
// Measured: ≤ 9e-8 (point-to-plane), ≤ 3.7e-6 (hybrid), equal inlier counts.
// Solve: float Cholesky of the same system. Alignment: the float loop follows the double
// loop to well within sensor noise.
constexpr double k_sum_rel_tol = 2e-3;
constexpr double k_solve_tol = 1e-4;     // max |ΔT| entry after one step
constexpr double k_align_rot_tol_deg = 0.05;
constexpr double k_align_trans_tol_m = 5e-4;
// Against the true motion of a synthetic pair: the depth is noise-free but quantised to 1 mm, and
// the two views see a little of the room that the other does not, so the loops converge a little
// off it. Measured (both methods, GPU and CPU): ≤ 5.6e-4° and ≤ 5.1e-5 m, on motions of 1.3° /
// 3.7 cm and 3.5° / 2.7 cm. Tolerances about 10× and 5× that, and 1/700 and 1/100 of the larger
// pair's motion: a loop that stopped early or stayed near the initial guess fails.
constexpr double k_truth_rot_tol_deg = 5e-3;
constexpr double k_truth_trans_tol_m = 2.5e-4;

struct LevelBuffers {
    std::vector<glm::vec4> surface;
    std::vector<float> intensity;
    std::vector<glm::uvec4> gradient;  // see depth::PyramidLevel::gradient
};

// The level as the GPU stores it (see depth::PyramidLevel): (depth, normal) where there is a
// normal, else 0.
LevelBuffers to_buffers(const FramePyramid& p, size_t level) {
    LevelBuffers out;
    const auto& depth = p.depth[level].pixels;
    const auto& normals = p.normals[level].pixels;
    for (size_t i = 0; i < depth.size(); ++i)
        out.surface.push_back(normals[i] != glm::dvec3(0.0) ? glm::vec4(float(depth[i]), glm::vec3(normals[i]))
                                                            : glm::vec4(0.0f));
    if (!p.intensity.empty()) {
        const Image<double>& intensity = p.intensity[level];
        const Image<glm::dvec2>& gradient = p.gradient[level];
        for (int y = 0; y < intensity.height; ++y)
            for (int x = 0; x < intensity.width; ++x) {
                const int right = std::min(x + 1, intensity.width - 1);  // the last column repeats itself
                out.intensity.push_back(float(intensity.at(x, y)));
                out.gradient.push_back(shader::pack_photometric(float(intensity.at(x, y)), float(intensity.at(right, y)),
                                                                glm::vec2(gradient.at(x, y)),
                                                                glm::vec2(gradient.at(right, y))));
            }
    }
    return out;
}

// The GPU reads float pyramids, and intensities and gradients from photometric records: give the
// CPU reference the same rounded and quantised values. Vertices are not stored on the GPU but rebuilt from the float depth, so the
// reference rebuilds them from it too.
FramePyramid rounded(const FramePyramid& p) {
    FramePyramid r = p;
    for (size_t l = 0; l < r.depth.size(); ++l) {
        for (auto& d : r.depth[l].pixels) d = double(float(d));
        r.vertices[l] = depth::reference::vertex_map(r.depth[l], r.intrinsics[l]);
    }
    for (auto& level : r.normals)
        for (auto& n : level.pixels) n = glm::dvec3(glm::vec3(n));
    for (size_t l = 0; l < r.intensity.size(); ++l) {
        auto& intensity = r.intensity[l].pixels;
        auto& gradient = r.gradient[l].pixels;
        for (size_t i = 0; i < intensity.size(); ++i) {
            const glm::vec3 q = shader::photometric_left(
                shader::pack_photometric(float(intensity[i]), 0.0f, glm::vec2(gradient[i]), glm::vec2(0.0f)));
            intensity[i] = q.x;
            gradient[i] = glm::dvec2(q.y, q.z);
        }
    }
    return r;
}

depth::PyramidLevel upload_level(graph::FrameGraph& g, const std::string& name, const LevelBuffers& b,
                                 const Intrinsics& k) {
    depth::PyramidLevel level;
    level.intrinsics = k;
    level.surface = gpu_run::upload(g, name + ".surface", b.surface);
    if (!b.intensity.empty()) {
        level.intensity = gpu_run::upload(g, name + ".intensity", b.intensity);
        level.gradient = gpu_run::upload(g, name + ".gradient", b.gradient);
    }
    return level;
}

reference::NormalEquations sum_partials(const std::vector<float>& partials) {
    reference::NormalEquations eq;
    if (partials.size() < HEADON_ICP_PARTIAL_STRIDE) return eq;
    const size_t end = std::min(partials.size(), size_t(partials[HEADON_ICP_ROWS_SLOT]) * HEADON_ICP_PARTIAL_STRIDE);
    for (size_t row = 0; row + HEADON_ICP_PARTIAL_STRIDE <= end; row += HEADON_ICP_PARTIAL_STRIDE) {
        for (int i = 0; i < 21; ++i) eq.ata[size_t(i)] += partials[row + size_t(i)];
        for (int i = 0; i < 6; ++i) eq.atb[size_t(i)] += partials[row + 21 + size_t(i)];
        eq.sq_residual += partials[row + 27];
        eq.count += partials[row + 28];
    }
    return eq;
}

Check compare_equations(const std::string& name, const reference::NormalEquations& gpu,
                        const reference::NormalEquations& cpu) {
    ErrorStats stats;
    double ata_scale = 0, atb_scale = 0;
    for (double v : cpu.ata) ata_scale = std::max(ata_scale, std::abs(v));
    for (double v : cpu.atb) atb_scale = std::max(atb_scale, std::abs(v));
    for (size_t i = 0; i < 21; ++i) stats.add((gpu.ata[i] - cpu.ata[i]) / std::max(ata_scale, 1e-30));
    for (size_t i = 0; i < 6; ++i) stats.add((gpu.atb[i] - cpu.atb[i]) / std::max(atb_scale, 1e-30));
    stats.add((gpu.sq_residual - cpu.sq_residual) / std::max(cpu.sq_residual, 1e-30));
    stats.add((gpu.count - cpu.count) / std::max(cpu.count, 1.0));
    Check c = stats.check(name, k_sum_rel_tol, "relative",
                          "inliers gpu " + std::to_string(int64_t(gpu.count)) + " cpu " + std::to_string(int64_t(cpu.count)));
    if (cpu.count < reference::min_inliers) {
        c.passed = false;
        c.detail += " (too few correspondences to be a meaningful check)";
    }
    return c;
}

}  // namespace

std::vector<Check> check_icp_kernels(gpu::Context& context, graph::TransientPool& pool, const ConformancePair& pair,
                                     const depth::DepthParams& depth_params, const IcpParams& icp_params) {
    std::vector<Check> checks;
    const std::string suffix = "." + pair.label;
    FramePyramid source = rounded(depth::reference::build_pyramid(pair.source.depth_mm, &pair.source.color,
                                                                  pair.source.intrinsics, depth_params));
    FramePyramid target = rounded(depth::reference::build_pyramid(pair.target.depth_mm, &pair.target.color,
                                                                  pair.target.intrinsics, depth_params));
    const size_t levels = source.vertices.size();

    for (Method method : {Method::point_to_plane, Method::hybrid}) {
        IcpParams params = icp_params;
        params.method = method;
        const std::string method_name = method == Method::hybrid ? "hybrid" : "point_to_plane";

        // One iteration at the finest level from the initial guess: the reduction and the step.
        std::vector<float> partials;
        std::vector<shader::IcpState> state_after;
        auto run = gpu_run::run_once(context, pool, [&](graph::FrameGraph& g) {
            auto src = upload_level(g, "conformance.source.l0", to_buffers(source, 0), source.intrinsics[0]);
            auto tgt = upload_level(g, "conformance.target.l0", to_buffers(target, 0), target.intrinsics[0]);
            std::vector<shader::IcpState> init{make_state(glm::mat4(pair.initial))};
            auto state = gpu_run::upload(g, "conformance.icp_state", init);
            graph::BufferHandle partial_handle;
            state = add_icp_iteration(g, src, tgt, state, partial_handle, 0, 0, params);
            gpu_run::read_into(g, "readback.partials", partial_handle, partials);
            gpu_run::read_into(g, "readback.state", state, state_after);
        });
        if (!run) {
            checks.push_back({"icp." + method_name + suffix, INFINITY, INFINITY, 0, false, "", run.error().reason});
            continue;
        }
        reference::NormalEquations gpu_eq = sum_partials(partials);
        reference::NormalEquations cpu_eq = reference::accumulate(source, target, 0, pair.initial, params);
        checks.push_back(compare_equations("icp.reduce." + method_name + suffix, gpu_eq, cpu_eq));

        // The step: the CPU solves the GPU's own sums, so only the solve and update differ.
        if (method == Method::point_to_plane) {
            ErrorStats stats;
            auto xi = reference::solve(gpu_eq);
            glm::dmat4 expected = xi ? reference::apply_increment(pair.initial, *xi) : pair.initial;
            glm::dmat4 got(state_after.at(0).target_from_source);
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 3; ++r) stats.add(got[c][r] - expected[c][r]);
            checks.push_back(stats.check("icp.solve" + suffix, k_solve_tol, "matrix entry"));
        }

        // The whole coarse-to-fine loop against the reference loop.
        std::vector<shader::IcpState> aligned;
        run = gpu_run::run_once(context, pool, [&](graph::FrameGraph& g) {
            depth::DepthPyramid src, tgt;
            for (size_t l = 0; l < levels; ++l) {
                src.levels.push_back(upload_level(g, "conformance.source.l" + std::to_string(l), to_buffers(source, l),
                                                  source.intrinsics[l]));
                tgt.levels.push_back(upload_level(g, "conformance.target.l" + std::to_string(l), to_buffers(target, l),
                                                  target.intrinsics[l]));
            }
            std::vector<shader::IcpState> init{make_state(glm::mat4(pair.initial))};
            auto state = gpu_run::upload(g, "conformance.icp_state", init);
            gpu_run::read_into(g, "readback.state", add_icp_alignment(g, src, tgt, state, params), aligned);
        });
        if (!run) {
            checks.push_back({"icp.align." + method_name + suffix, INFINITY, INFINITY, 0, false, "", run.error().reason});
            continue;
        }
        glm::dmat4 cpu_pose = reference::align(source, target, pair.initial, params);
        glm::dmat4 gpu_pose(aligned.at(0).target_from_source);
        ErrorStats rot, trans;
        rot.add(rotation_between_deg(cpu_pose, gpu_pose));
        trans.add(glm::length(glm::dvec3(cpu_pose[3]) - glm::dvec3(gpu_pose[3])));
        const std::string motion = pair.truth ? "true motion " + std::to_string(rotation_angle_deg(*pair.truth)) + " deg, " +
                                                    std::to_string(glm::length(glm::dvec3((*pair.truth)[3]))) + " m"
                                              : std::string();
        checks.push_back(rot.check("icp.align." + method_name + ".rotation" + suffix, k_align_rot_tol_deg, "deg", motion));
        checks.push_back(trans.check("icp.align." + method_name + ".translation" + suffix, k_align_trans_tol_m, "m", motion));
        if (pair.truth) {
            // Both loops against the motion the pair was rendered with.
            ErrorStats truth_rot, truth_trans;
            char detail[160];
            std::snprintf(detail, sizeof(detail), "gpu %.3g deg %.3g m, cpu %.3g deg %.3g m from the true motion",
                          rotation_between_deg(*pair.truth, gpu_pose),
                          glm::length(glm::dvec3((*pair.truth)[3]) - glm::dvec3(gpu_pose[3])),
                          rotation_between_deg(*pair.truth, cpu_pose),
                          glm::length(glm::dvec3((*pair.truth)[3]) - glm::dvec3(cpu_pose[3])));
            for (const glm::dmat4& pose : {gpu_pose, cpu_pose}) {
                truth_rot.add(rotation_between_deg(*pair.truth, pose));
                truth_trans.add(glm::length(glm::dvec3((*pair.truth)[3]) - glm::dvec3(pose[3])));
            }
            checks.push_back(truth_rot.check("icp.align." + method_name + ".truth_rotation" + suffix,
                                             k_truth_rot_tol_deg, "deg", detail));
            checks.push_back(truth_trans.check("icp.align." + method_name + ".truth_translation" + suffix,
                                               k_truth_trans_tol_m, "m", detail));
        }
    }
    return checks;
}

}  // namespace headon::icp
