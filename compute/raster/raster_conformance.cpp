#include "compute/raster/raster_conformance.h"

#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "common/raster_interface.h"
#include "compute/common/gpu_run.h"
#include "compute/raster/raster_passes.h"
#include "compute/raster/raster_reference.h"
#include "compute/raster/synthetic_mesh.h"

namespace headon::raster {

using conformance::Check;
using conformance::ErrorStats;

namespace {

struct Scene {
    Intrinsics k{525.0, 525.0, 319.7, 241.3, 640, 480};
    double near_m = 0.05;
    SyntheticMesh sphere = make_uv_sphere(0.12f, 48, 96);
    SyntheticMesh grid = make_grid(0.5f, 0.4f, 20, 20);
    // The sphere is drawn with smooth (radial) vertex normals, the grid with face normals: both paths.
    std::vector<glm::vec4> sphere_normals = [this] {
        std::vector<glm::vec4> n;
        for (const auto& p : sphere.positions) n.push_back(glm::vec4(glm::normalize(glm::vec3(p)), 0.0f));
        return n;
    }();
    glm::dmat4 sphere_pose = glm::translate(glm::dmat4(1.0), glm::dvec3(0.02, -0.01, 0.7)) *
                             glm::rotate(glm::dmat4(1.0), 0.3, glm::normalize(glm::dvec3(1, 1, 0)));
    glm::dmat4 grid_pose = glm::translate(glm::dmat4(1.0), glm::dvec3(-0.05, 0.03, 0.9)) *
                           glm::rotate(glm::dmat4(1.0), 0.5, glm::dvec3(0, 1, 0)) *
                           glm::rotate(glm::dmat4(1.0), 0.2, glm::dvec3(1, 0, 0));
};

void raycast(reference::RaycastImage& image, const Scene& s, const SyntheticMesh& mesh, const glm::dmat4& pose,
             uint32_t offset, const std::vector<glm::vec4>& normals) {
    std::vector<glm::dvec3> vertex_normals;
    for (const auto& n : normals) vertex_normals.push_back(glm::dvec3(n));
    std::vector<glm::dvec3> positions;
    for (const auto& p : mesh.positions) positions.push_back(glm::dvec3(p));
    std::vector<glm::uvec3> triangles;
    for (const auto& t : mesh.triangles) triangles.push_back(glm::uvec3(t));
    reference::raycast_mesh(image, s.k, positions, triangles, pose, s.near_m, offset, vertex_normals);
}

Result<RasterReadback> render(gpu::Context& context, graph::TransientPool& pool, const Scene& s) {
    RasterReadback out;
    auto ok = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
        MeshRasterInput meshes[2] = {
            {gpu_run::upload(graph, "raster.sphere.positions", s.sphere.positions),
             gpu_run::upload(graph, "raster.sphere.triangles", s.sphere.triangles), s.sphere.triangle_count(),
             glm::mat4(s.sphere_pose), 0, gpu_run::upload(graph, "raster.sphere.normals", s.sphere_normals)},
            {gpu_run::upload(graph, "raster.grid.positions", s.grid.positions),
             gpu_run::upload(graph, "raster.grid.triangles", s.grid.triangles), s.grid.triangle_count(),
             glm::mat4(s.grid_pose), s.sphere.triangle_count(), {}},
        };
        RasterTargets t = add_mesh_raster(graph, {s.k, float(s.near_m)}, meshes);
        read_back(graph, t, out);
        RasterView coverage_view{s.k, float(s.near_m)};
        coverage_view.coverage_only = true;
        const RasterTargets c = add_mesh_raster(graph, coverage_view, meshes);
        gpu_run::read_into(graph, "raster.coverage_only.ids",
                           graph.copy_image_to_new_buffer("raster.coverage_only.ids.copy", c.triangle_id), out.coverage_triangle);
        gpu_run::read_into(graph, "raster.coverage_only.barycentrics",
                           graph.copy_image_to_new_buffer("raster.coverage_only.barycentrics.copy", c.barycentric),
                           out.coverage_barycentric);
    });
    if (!ok) return ok.error();
    return out;
}

std::string format(const char* fmt, auto... args) {
    char buffer[256];
    std::snprintf(buffer, sizeof(buffer), fmt, args...);
    return buffer;
}

}  // namespace

void read_back(graph::FrameGraph& graph, const RasterTargets& t, RasterReadback& out) {
    gpu_run::read_into(graph, "raster.depth.readback", graph.copy_image_to_new_buffer("raster.depth.copy", t.depth),
                       out.depth);
    gpu_run::read_into(graph, "raster.triangle_id.readback",
                       graph.copy_image_to_new_buffer("raster.triangle_id.copy", t.triangle_id), out.triangle);
    gpu_run::read_into(graph, "raster.barycentric.readback",
                       graph.copy_image_to_new_buffer("raster.barycentric.copy", t.barycentric), out.barycentric);
    gpu_run::read_into(graph, "raster.colour.readback", graph.copy_image_to_new_buffer("raster.colour.copy", t.colour),
                       out.colour);
    gpu_run::read_into(graph, "raster.normal.readback", graph.copy_image_to_new_buffer("raster.normal.copy", t.normal),
                       out.normal);
}

std::vector<Check> check_raster(gpu::Context& context, graph::TransientPool& pool) {
    const Scene s;
    auto gpu = render(context, pool, s);
    if (!gpu) {
        Check failed{"raster.depth"};
        failed.detail = gpu.error().reason;
        return {failed};
    }
    auto ref = reference::RaycastImage::empty(s.k);
    raycast(ref, s, s.sphere, s.sphere_pose, 0, s.sphere_normals);
    raycast(ref, s, s.grid, s.grid_pose, s.sphere.triangle_count(), {});
    auto checks = compare_with_raycast(*gpu, ref, s.k, "raster");
    size_t differing = 0;
    const size_t pixels = gpu->triangle.size();
    const bool sized = gpu->coverage_triangle.size() == pixels && gpu->coverage_barycentric.size() == pixels && pixels > 0;
    for (size_t px = 0; sized && px < pixels; ++px)
        if (gpu->coverage_triangle[px] != gpu->triangle[px] || gpu->coverage_barycentric[px] != gpu->barycentric[px]) ++differing;
    const double fraction = sized ? double(differing) / double(pixels) : 1.0;
    checks.push_back({"raster.coverage_only", fraction, fraction, 0.0, sized && differing == 0, "fraction",
                      format("%zu of %zu pixels differ from the full pass", differing, pixels)});
    checks.push_back(check_raster_shading(context, pool));
    return checks;
}

std::vector<Check> compare_with_raycast(const RasterReadback& gpu_images, const reference::RaycastImage& ref,
                                        const Intrinsics& k, const std::string& prefix) {
    const RasterReadback* gpu = &gpu_images;
    const size_t n = size_t(k.width) * size_t(k.height);
    if (gpu->depth.size() != n || gpu->triangle.size() != n || gpu->barycentric.size() != n || gpu->normal.size() != n ||
        ref.depth.size() != n) {
        Check failed{prefix + ".depth"};
        failed.detail = "target sizes differ from the intrinsics";
        return {failed};
    }
    const int w = k.width, h = k.height;
    ErrorStats depth, bary, normal;
    size_t both = 0, same = 0, grazing = 0, mismatched = 0, boundary = 0, interior = 0, interior_agree = 0;
    for (int j = 0; j < h; ++j) {
        for (int i = 0; i < w; ++i) {
            const size_t px = size_t(j) * w + i;
            const bool ref_hit = ref.depth[px] > 0;
            const bool gpu_hit = gpu->triangle[px] != HEADON_RASTER_EMPTY_TRIANGLE;
            if (ref_hit != gpu_hit) ++mismatched;
            if (!ref_hit) continue;
            bool edge = false, on_boundary = false;
            for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di) {
                    const int x = i + di, y = j + dj;
                    const bool inside = x >= 0 && y >= 0 && x < w && y < h;
                    const uint32_t id = inside ? ref.triangle[size_t(y) * w + x] : ~0u;
                    edge = edge || id != ref.triangle[px];
                    if ((di == 0) != (dj == 0)) on_boundary = on_boundary || id == ~0u;
                }
            boundary += on_boundary;
            if (!edge) {
                ++interior;
                interior_agree += gpu->triangle[px] == ref.triangle[px];
            }
            if (!gpu_hit) continue;
            ++both;
            if (gpu->triangle[px] != ref.triangle[px]) continue;
            ++same;
            const glm::dvec3 ray = glm::normalize(glm::dvec3((i + 0.5 - k.cx) / k.fx, (j + 0.5 - k.cy) / k.fy, 1));
            if (std::abs(glm::dot(ray, ref.normal[px])) < 0.2) {
                ++grazing;
                continue;
            }
            depth.add(double(gpu->depth[px]) - ref.depth[px]);
            const glm::dvec2 db = glm::dvec2(gpu->barycentric[px]) - ref.barycentric[px];
            bary.add(std::max(std::abs(db.x), std::abs(db.y)));
            const glm::dvec3 gn(gpu->normal[px]);
            normal.add(std::acos(std::clamp(glm::dot(gn, ref.normal[px]) / std::max(glm::length(gn), 1e-30), -1.0, 1.0)));
        }
    }
    const double id_disagreement = interior ? 1.0 - double(interior_agree) / double(interior) : 1.0;
    const double coverage = boundary ? double(mismatched) / double(boundary) : 1.0;
    const std::string counts = format("%zu pixels both hit, %zu same triangle, %zu grazing skipped", both, same, grazing);

    std::vector<Check> checks;
    checks.push_back(depth.check(prefix + ".depth", 1e-4, "m", counts));
    Check id{prefix + ".triangle_id", id_disagreement, id_disagreement, 1e-3, interior > 0 && id_disagreement <= 1e-3,
             "fraction", format("%zu of %zu interior pixels agree", interior_agree, interior)};
    checks.push_back(id);
    Check cov{prefix + ".coverage", coverage, coverage, 0.05, boundary > 0 && coverage <= 0.05, "fraction",
              format("%zu mismatched pixels, %zu silhouette boundary pixels", mismatched, boundary)};
    checks.push_back(cov);
    checks.push_back(bary.check(prefix + ".barycentric", 2e-3, "weight", counts));
    checks.push_back(normal.check(prefix + ".normal", 1e-3, "rad", counts));
    return checks;
}

Check check_raster_depth(gpu::Context& context, graph::TransientPool& pool) {
    auto checks = check_raster(context, pool);
    Check depth = checks[0];
    for (size_t c = 1; c < checks.size() && c < 3; ++c) {
        depth.passed = depth.passed && checks[c].passed;
        depth.detail += format("; %s %.3g (tolerance %.3g): ", checks[c].name.c_str(), checks[c].max_err,
                               checks[c].tolerance) + checks[c].detail;
    }
    return depth;
}

}  // namespace headon::raster
