#include "compute/tsdf/tsdf_conformance.h"

#include <cmath>

#include "common/icp_interface.h"
#include "compute/common/gpu_run.h"
#include "compute/common/synthetic_scene.h"
#include "compute/depth/depth_upload.h"
#include "compute/icp/icp_passes.h"
#include "compute/tsdf/tsdf_reference.h"
#include "compute/tsdf/tsdf_volume.h"
#include "engine/util/pixel_packing.h"

namespace headon::tsdf {

namespace {

using conformance::Check;
using conformance::ErrorStats;

// Tolerances. The reference runs the GPU's own inputs (its float depth, its volume for ray casting),
// so what remains is float against double rounding: a tsdf is an average of ratios ≤ 1 (≈1e-7
// relative), colours are re-rounded to 8 bits at every update (≤ 0.5/255 each, averaged: < 1/255
// after two frames), and a ray-cast hit is placed by secant steps whose float evaluation moves it
// by ≈1e-6 m; the depth tolerance (0.5 mm, 1/20 voxel) also covers a ray whose nearest-voxel sample
// rounds into the neighbouring voxel and brackets the crossing one step later. Such rays may also
// find the surface in one rounding and not the other: at most 0.1% of the hits.
constexpr double k_tsdf_tol = 1e-5;
constexpr double k_colour_tol = 1.0 / 255.0 + 1e-6;
constexpr double k_depth_tol_m = 5e-4;
constexpr double k_normal_tol_rad = 1e-3;
constexpr double k_hit_mismatch_tol = 1e-3;  // hits, and normals present on one side only
constexpr double k_min_gradient = 0.02;  // per voxel; a surface has ≈ voxel/μ = 0.2
// How much the checks above may leave out: voxels whose projection lies within 10⁻³ px of a pixel
// edge or whose distance lies within 10 µm of −μ (and blocks the reference marks so), and rays
// with a sample that float could round into another voxel. The inputs are fixed, so these counts
// change only when the rules or the kernels do; a change that skipped its way to passing (the ray
// rule once skipped 143 875, then 225 926 rays of 307 200) must fail. Measured: voxels 4.2%
// (synthetic, 89 208 of 2 142 208) and 1.2% (7-Scenes, 22 248); rays 4.1% (12 719) and 5.5%
// (16 928) of 307 200. Bounds: 1.5× the larger of the two.
constexpr double k_max_skipped_voxel_fraction = 0.063;
constexpr double k_max_ambiguous_ray_fraction = 0.083;

Image<double> widen(const std::vector<float>& depth, int w, int h) {
    Image<double> out(w, h);
    for (size_t i = 0; i < depth.size(); ++i) out.pixels[i] = depth[i];
    return out;
}

std::vector<float> metres(const Image<uint16_t>& mm) {
    std::vector<float> out(mm.pixels.size());
    for (size_t i = 0; i < out.size(); ++i) out[i] = float(mm.pixels[i]) * 0.001f;
    return out;
}

reference::BlockSet touched_blocks(const VolumeSnapshot& s) {
    reference::BlockSet out;
    for (uint32_t i = 0; i < std::min<uint32_t>(s.counters.touched, uint32_t(s.touched.size())); ++i)
        out.insert(glm::ivec3(s.blocks[s.touched[i]]));
    return out;
}

Check failed(const std::string& name, const std::string& why) {
    return {name, INFINITY, INFINITY, 0, false, "", why};
}

}  // namespace

std::vector<Check> check_tsdf_kernels(gpu::Context& context, graph::TransientPool& pool,
                                      const icp::ConformancePair& pair, const TsdfParams& params) {
    const std::string suffix = "." + pair.label;
    const Intrinsics& k = pair.target.intrinsics;
    const depth::ConformanceFrame* frames[2] = {&pair.target, &pair.source};
    const glm::dmat4 poses[2] = {glm::dmat4(1.0), synthetic::rigid({0.02, -0.03, 0.01}, {0.03, 0.01, -0.02})};

    auto volume = TsdfVolume::create(context, params, "tsdf.conformance");
    if (!volume) return {failed("tsdf.allocate" + suffix, volume.error().reason)};
    reference::Volume cpu;
    cpu.params = params;
    std::vector<Check> checks;
    ErrorStats allocation;
    std::string allocation_detail;
    VolumeSnapshot snapshot;
    for (int f = 0; f < 2; ++f) {
        const std::vector<float> depth = metres(frames[f]->depth_mm);
        const std::vector<uint32_t> rgba = depth::pack_rgba(frames[f]->color);
        const shader::IcpState identity = icp::make_state(glm::mat4(1.0f));
        auto ok = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
            VolumeHandles v = volume->import(graph);
            graph::BufferHandle d = gpu_run::upload(graph, "tsdf.conformance.depth", depth);
            graph::BufferHandle c = gpu_run::upload(graph, "tsdf.conformance.rgba", rgba);
            graph::BufferHandle pose = graph.upload_new_buffer("tsdf.conformance.pose", &identity, sizeof(identity));
            volume->add_integrate(graph, v, d, c, pose, glm::mat4(poses[f]), k, uint32_t(f + 1));
        });
        if (!ok) return {failed("tsdf.allocate" + suffix, "GPU run failed: " + ok.error().reason)};
        auto s = volume->download(context, pool);
        if (!s) return {failed("tsdf.allocate" + suffix, "download failed: " + s.error().reason)};
        snapshot = std::move(*s);

        const Image<double> depth_d = widen(depth, k.width, k.height);
        const reference::BandBlocks band = reference::band_blocks(depth_d, k, poses[f], params);
        const reference::BlockSet gpu_blocks = touched_blocks(snapshot);
        size_t missing = 0, extra = 0;
        for (const auto& b : band.subset) missing += gpu_blocks.count(b) ? 0 : 1;
        for (const auto& b : gpu_blocks) extra += band.superset.count(b) ? 0 : 1;
        allocation.add(double(missing + extra));
        allocation_detail += "frame " + std::to_string(f) + ": " + std::to_string(gpu_blocks.size()) + " GPU blocks, " +
                             std::to_string(band.subset.size()) + "…" + std::to_string(band.superset.size()) +
                             " reference, " + std::to_string(missing) + " missing, " + std::to_string(extra) + " extra; ";
        Image<glm::u8vec3> colour = frames[f]->color;
        reference::integrate(cpu, depth_d, &colour, k, poses[f]);
    }
    if (snapshot.counters.overflow & (HEADON_TSDF_OVERFLOW_BLOCKS | HEADON_TSDF_OVERFLOW_PROBES))
        return {failed("tsdf.allocate" + suffix, "the conformance volume overflowed")};
    checks.push_back(allocation.check("tsdf.allocate" + suffix, 0.0, "blocks", allocation_detail));

    // Integration: every voxel of every block both sides hold, except where rounding may decide.
    ErrorStats tsdf_err, colour_err;
    size_t compared = 0, skipped = 0;
    for (uint32_t i = 0; i < std::min<uint32_t>(snapshot.counters.blocks, uint32_t(snapshot.blocks.size())); ++i) {
        auto it = cpu.blocks.find(glm::ivec3(snapshot.blocks[i]));
        if (it == cpu.blocks.end() || it->second->ambiguous) {
            skipped += 512;
            continue;
        }
        for (int v = 0; v < 512; ++v) {
            const reference::Voxel& r = it->second->voxels[v];
            if (r.ambiguous) {
                ++skipped;
                continue;
            }
            const glm::vec2 g = snapshot.voxels[size_t(i) * 512 + v];
            ++compared;
            tsdf_err.add(std::max(std::abs(double(g.x) - r.tsdf), std::abs(double(g.y) - r.weight)));
            if (r.weight > 0 && !snapshot.colours.empty()) {
                const uint32_t c = snapshot.colours[size_t(i) * 512 + v];
                const glm::dvec3 gc = unpack_rgb_unit(c);
                const glm::dvec3 d = glm::abs(gc - r.rgb);
                colour_err.add(std::max(d.x, std::max(d.y, d.z)));
            }
        }
    }
    const std::string voxel_detail = std::to_string(compared) + " voxels compared (tsdf and weight), " +
                                     std::to_string(skipped) + " ambiguous skipped";
    checks.push_back(tsdf_err.check("tsdf.integrate" + suffix, k_tsdf_tol, "tsdf", voxel_detail));
    checks.push_back(colour_err.check("tsdf.integrate.colour" + suffix, k_colour_tol, "rgb"));
    ErrorStats voxels_skipped;
    voxels_skipped.add(compared + skipped ? double(skipped) / double(compared + skipped) : INFINITY);
    checks.push_back(voxels_skipped.check("tsdf.integrate.skipped" + suffix, k_max_skipped_voxel_fraction, "fraction",
                                          voxel_detail));

    // Ray casting the GPU's volume from the second pose.
    const glm::dmat4 camera_from_world = glm::inverse(poses[1]);
    std::vector<float> gpu_depth;
    std::vector<glm::vec4> gpu_surface;
    auto ok = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
        VolumeHandles v = volume->import(graph);
        RaycastOutput out = volume->add_raycast(graph, v, glm::mat4(camera_from_world), k);
        gpu_run::read_into(graph, "tsdf.conformance.raycast.depth", out.depth, gpu_depth);
        gpu_run::read_into(graph, "tsdf.conformance.raycast.surface", out.surface, gpu_surface);
    });
    if (!ok) {
        checks.push_back(failed("tsdf.raycast.depth" + suffix, "GPU run failed: " + ok.error().reason));
        return checks;
    }
    const reference::Volume gpu_volume = reference::from_snapshot(snapshot, params);
    const reference::RaycastImage ref = reference::raycast(gpu_volume, k, camera_from_world);
    ErrorStats depth_err, normal_err;
    size_t hits = 0, mismatched = 0, ambiguous = 0, moved = 0, flat = 0;
    for (size_t px = 0; px < ref.depth.size(); ++px) {
        if (ref.ambiguous[px]) {
            ++ambiguous;
            continue;
        }
        const bool rh = ref.depth[px] > 0, gh = gpu_depth[px] > 0;
        hits += rh;
        if (rh != gh) {
            ++mismatched;
            continue;
        }
        if (!rh) continue;
        depth_err.add(double(gpu_depth[px]) - ref.depth[px]);
        const glm::dvec3 gn(gpu_surface[px].y, gpu_surface[px].z, gpu_surface[px].w);
        const bool rn = glm::length(ref.normal[px]) > 0, gnv = gpu_surface[px].x != 0.0f;
        // A normal is compared where both traced to the same point: a hit placed elsewhere within
        // the depth tolerance may sit in another trilinear cell, whose gradient differs.
        if (rn != gnv) {
            ++mismatched;
            continue;
        }
        if (!rn) continue;
        // The normal kernel is the field's gradient at the GPU's hit point: the reference evaluates
        // it there (hits placed a few µm apart would see a turned gradient on a curved field).
        const glm::dvec3 ray_camera = glm::normalize(
            glm::dvec3(((px % k.width) + 0.5 - k.cx) / k.fx, ((px / k.width) + 0.5 - k.cy) / k.fy, 1.0));
        const glm::dvec3 x = glm::dvec3(poses[1] * glm::dvec4(ray_camera * (double(gpu_depth[px]) / ray_camera.z), 1.0));
        double value;
        glm::dvec3 gradient;
        if (!reference::trilinear_at(gpu_volume, x, value, gradient)) {
            ++moved;
            continue;
        }
        // Where the field is nearly flat (|∇| well below the voxel/μ of a surface) the direction is
        // float cancellation noise.
        if (glm::length(gradient) < k_min_gradient) {
            ++flat;
            continue;
        }
        const glm::dvec3 rn_at = glm::normalize(glm::dmat3(camera_from_world) * gradient);
        normal_err.add(std::acos(std::clamp(glm::dot(glm::normalize(gn), rn_at), -1.0, 1.0)));
    }
    const std::string hit_detail = std::to_string(hits) + " reference hits, " + std::to_string(mismatched) +
                                   " differ, " + std::to_string(ambiguous) + " ambiguous rays skipped";
    checks.push_back(depth_err.check("tsdf.raycast.depth" + suffix, k_depth_tol_m, "m", hit_detail));
    checks.push_back(normal_err.check("tsdf.raycast.normal" + suffix, k_normal_tol_rad, "rad",
                                      std::to_string(moved) + " GPU hits in a cell with an unobserved corner and " + std::to_string(flat) +
                                          " with |∇tsdf| < 0.02/voxel not compared"));
    ErrorStats hit_err;
    hit_err.add(hits ? double(mismatched) / double(hits) : INFINITY);
    checks.push_back(hit_err.check("tsdf.raycast.hits" + suffix, k_hit_mismatch_tol, "fraction", hit_detail));
    ErrorStats rays_skipped;
    rays_skipped.add(ref.depth.empty() ? INFINITY : double(ambiguous) / double(ref.depth.size()));
    checks.push_back(rays_skipped.check("tsdf.raycast.skipped" + suffix, k_max_ambiguous_ray_fraction, "fraction",
                                        hit_detail + " of " + std::to_string(ref.depth.size())));
    return checks;
}

}  // namespace headon::tsdf
