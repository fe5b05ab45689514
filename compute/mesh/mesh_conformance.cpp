#include "compute/mesh/mesh_conformance.h"

#include <algorithm>
#include <cmath>

#include "compute/common/gpu_run.h"
#include "compute/icp/icp_passes.h"
#include "compute/mesh/marching_cubes.h"
#include "compute/mesh/mc_reference.h"
#include "compute/tsdf/tsdf_reference.h"

namespace headon::mesh {

namespace {

using conformance::Check;
using conformance::ErrorStats;
using reference::EdgeKey;

// Vertex positions are s = f₀/(f₀ − f₁) along an edge from the same float tsdf values: float
// rounding only (≈1e-7 relative of metres-scale coordinates). Topology is decided on the stored
// floats on both sides, so the triangle sets must match exactly.
constexpr double k_position_tol_m = 1e-5;

std::array<EdgeKey, 3> canonical(std::array<EdgeKey, 3> t) {
    while (!(t[0] < t[1] || t[0] == t[1]) || !(t[0] < t[2] || t[0] == t[2])) std::rotate(t.begin(), t.begin() + 1, t.end());
    return t;
}
bool less(const std::array<EdgeKey, 3>& a, const std::array<EdgeKey, 3>& b) {
    for (int i = 0; i < 3; ++i) {
        if (a[i] < b[i]) return true;
        if (b[i] < a[i]) return false;
    }
    return false;
}

}  // namespace

std::vector<Check> check_mesh_kernels(gpu::Context& context, graph::TransientPool& pool,
                                      const depth::ConformanceFrame& frame) {
    const std::string suffix = "." + frame.label;
    const tsdf::TsdfParams params{.voxel_size_m = 0.01f};
    auto fail = [&](const std::string& why) { return std::vector<Check>{{"mesh.vertices" + suffix, INFINITY, INFINITY, 0, false, "", why}}; };
    auto volume = tsdf::TsdfVolume::create(context, params, "mesh.conformance.tsdf");
    if (!volume) return fail(volume.error().reason);
    std::vector<float> depth(frame.depth_mm.pixels.size());
    for (size_t i = 0; i < depth.size(); ++i) depth[i] = float(frame.depth_mm.pixels[i]) * 0.001f;
    const shader::IcpState identity = icp::make_state(glm::mat4(1.0f));
    shader::TsdfCounters counters{};
    auto ok = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
        tsdf::VolumeHandles v = volume->import(graph);
        graph::BufferHandle pose = graph.upload_new_buffer("mesh.conformance.pose", &identity, sizeof(identity));
        volume->add_integrate(graph, v, gpu_run::upload(graph, "mesh.conformance.depth", depth), {}, pose,
                              glm::mat4(1.0f), frame.intrinsics, 1);
        volume->add_counters_readback(graph, v, counters);
    });
    if (!ok) return fail("GPU fusion failed: " + ok.error().reason);
    auto gpu = extract_mesh(context, pool, *volume, counters.blocks);
    if (!gpu) return fail(gpu.error().reason);
    auto snapshot = volume->download(context, pool);
    if (!snapshot) return fail(snapshot.error().reason);
    const reference::Mesh ref = reference::marching_cubes(tsdf::reference::from_snapshot(*snapshot, params), 1.0);

    ErrorStats position;
    size_t missing = 0;
    std::vector<EdgeKey> gpu_keys;
    for (size_t i = 0; i < gpu->edges.size(); ++i) {
        const EdgeKey key{glm::ivec3(gpu->edges[i]), gpu->edges[i].w};
        gpu_keys.push_back(key);
        auto it = ref.vertices.find(key);
        if (it == ref.vertices.end()) {
            ++missing;
            position.add(INFINITY);
            continue;
        }
        position.add(glm::length(glm::dvec3(gpu->mesh.positions[i]) - it->second));
    }
    const size_t extra = ref.vertices.size() > gpu_keys.size() - missing ? ref.vertices.size() - (gpu_keys.size() - missing) : 0;
    if (extra) position.add(INFINITY);
    std::vector<Check> checks;
    checks.push_back(position.check("mesh.vertices" + suffix, k_position_tol_m, "m",
                                    std::to_string(gpu_keys.size()) + " GPU vertices, " + std::to_string(ref.vertices.size()) +
                                        " reference, " + std::to_string(missing) + " unknown, " + std::to_string(extra) +
                                        " missing"));

    std::vector<std::array<EdgeKey, 3>> g, r;
    for (const auto& t : gpu->mesh.triangles) g.push_back(canonical({gpu_keys[t.x], gpu_keys[t.y], gpu_keys[t.z]}));
    for (const auto& t : ref.triangles) r.push_back(canonical(t));
    std::sort(g.begin(), g.end(), less);
    std::sort(r.begin(), r.end(), less);
    std::vector<std::array<EdgeKey, 3>> only_gpu, only_ref;
    std::set_difference(g.begin(), g.end(), r.begin(), r.end(), std::back_inserter(only_gpu), less);
    std::set_difference(r.begin(), r.end(), g.begin(), g.end(), std::back_inserter(only_ref), less);
    ErrorStats topology;
    topology.add(double(only_gpu.size() + only_ref.size()));
    checks.push_back(topology.check("mesh.triangles" + suffix, 0.0, "triangles",
                                    std::to_string(g.size()) + " GPU, " + std::to_string(r.size()) + " reference, " +
                                        std::to_string(only_gpu.size()) + " only on the GPU, " +
                                        std::to_string(only_ref.size()) + " only in the reference"));
    return checks;
}

}  // namespace headon::mesh
