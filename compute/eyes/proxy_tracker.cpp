#include "compute/eyes/proxy_tracker.h"

#include <cmath>
#include <cstring>

#include "compute/depth/depth_passes.h"
#include "compute/depth/depth_upload.h"
#include "compute/icp/icp_passes.h"
#include "compute/raster/raster_passes.h"
#include "engine/graph/frame_graph.h"
#include "engine/util/statistics.h"

namespace headon::eyes {

namespace {

// The proxy's geometry, uploaded into its persistent buffers by the first graph only.
struct ProxyHandles {
    graph::BufferHandle positions, triangles;
};

}  // namespace

ProxyTracker::ProxyTracker(gpu::Context& context, const Intrinsics& intrinsics, const ProxyTrackerParams& params)
    : m_context(context), m_intrinsics(intrinsics), m_params(params), m_pool(context) {}

Result<std::unique_ptr<ProxyTracker>> ProxyTracker::create(gpu::Context& context, const Intrinsics& intrinsics,
                                                           const io::TriangleMesh& proxy, const ProxyTrackerParams& params) {
    if (auto ok = depth::validate(params.depth, intrinsics); !ok) return ok.error();
    if (params.depth.levels > int(params.icp.iterations.size()))
        return make_error("eye tracking: levels must be between 1 and " + std::to_string(params.icp.iterations.size()));
    if (proxy.triangles.empty()) return make_error("the proxy mesh has no triangles");
    std::unique_ptr<ProxyTracker> t(new ProxyTracker(context, intrinsics, params));
    for (const auto& p : proxy.positions) t->m_position_data.emplace_back(p, 1.0f);
    for (const auto& tri : proxy.triangles) t->m_triangle_data.emplace_back(tri, 0u);
    auto make = [&](size_t bytes, const char* name) -> Result<gpu::Buffer> {
        return gpu::Buffer::create(context, {.size = bytes, .name = name});
    };
    auto positions = make(t->m_position_data.size() * sizeof(glm::vec4), "eyes.proxy.positions");
    if (!positions) return positions.error();
    auto triangles = make(t->m_triangle_data.size() * sizeof(glm::uvec4), "eyes.proxy.triangles");
    if (!triangles) return triangles.error();
    auto state = make(sizeof(shader::IcpState), "eyes.icp.state");
    if (!state) return state.error();
    t->m_positions = std::move(*positions), t->m_triangles = std::move(*triangles), t->m_state = std::move(*state);
    return t;
}

namespace {

graph::BufferHandle draw_proxy_depth(graph::FrameGraph& graph, gpu::Buffer& positions, gpu::Buffer& triangles,
                                     const std::vector<glm::vec4>& position_data,
                                     const std::vector<glm::uvec4>& triangle_data, bool& uploaded,
                                     const Intrinsics& k, const glm::dmat4& camera_from_proxy) {
    ProxyHandles h{graph.import_buffer("eyes.proxy.positions", positions),
                   graph.import_buffer("eyes.proxy.triangles", triangles)};
    if (!uploaded) {
        h.positions = graph.add_upload("eyes.proxy.positions.upload", h.positions, position_data.data(),
                                       position_data.size() * sizeof(glm::vec4));
        h.triangles = graph.add_upload("eyes.proxy.triangles.upload", h.triangles, triangle_data.data(),
                                       triangle_data.size() * sizeof(glm::uvec4));
        uploaded = true;
    }
    raster::MeshRasterInput mesh{h.positions, h.triangles, uint32_t(triangle_data.size()), glm::mat4(camera_from_proxy), 0, {}};
    raster::RasterTargets targets = raster::add_mesh_raster(graph, {k, 0.05f}, mesh);
    return graph.copy_image_to_new_buffer("eyes.proxy.depth", targets.depth);
}

}  // namespace

Result<Image<float>> ProxyTracker::draw_depth(const glm::dmat4& camera_from_proxy) {
    Image<float> out(m_intrinsics.width, m_intrinsics.height);
    graph::FrameGraph graph(&m_context, &m_pool);
    graph::BufferHandle drawn = draw_proxy_depth(graph, m_positions, m_triangles, m_position_data, m_triangle_data,
                                                 m_uploaded, m_intrinsics, camera_from_proxy);
    graph.add_readback("eyes.proxy.depth.readback", drawn, [&](const std::byte* data, size_t size) {
        std::memcpy(out.pixels.data(), data, std::min(size, out.pixels.size() * sizeof(float)));
    });
    if (auto ok = graph.compile(); !ok) return ok.error();
    if (auto ok = graph.execute(); !ok) return ok.error();
    return out;
}

Result<ProxyAlignment> ProxyTracker::align(const Image<uint16_t>& depth_mm, const glm::dmat4& start) {
    graph::FrameGraph graph(&m_context, &m_pool);
    auto uploaded = depth::add_frame_upload(graph, m_intrinsics, depth_mm, nullptr, false, "eye tracking", "eyes");
    if (!uploaded) return uploaded.error();
    depth::DepthPyramid frame = depth::add_depth_preprocessing(graph, *uploaded, m_params.depth);

    // The proxy seen from the starting pose, as a pyramid ICP can align to (as ModelTracker does
    // with its ray cast).
    graph::BufferHandle drawn = draw_proxy_depth(graph, m_positions, m_triangles, m_position_data, m_triangle_data,
                                                 m_uploaded, m_intrinsics, start);
    depth::DepthPyramid target;
    target.levels.push_back(
        {m_intrinsics, drawn, depth::add_vertex_normal(graph, drawn, m_intrinsics, 0, m_params.depth), {}, {}});
    for (int level = 1; level < m_params.depth.levels; ++level) {
        const depth::PyramidLevel& fine = target.levels.back();
        const Intrinsics k = m_intrinsics.at_level(level);
        graph::BufferHandle d = depth::add_downsample(graph, fine.depth, fine.intrinsics, level, m_params.depth);
        target.levels.push_back({k, d, depth::add_vertex_normal(graph, d, k, level, m_params.depth), {}, {}});
    }
    const shader::IcpState initial = icp::make_state(glm::mat4(1.0f));
    graph::BufferHandle state =
        graph.add_upload("eyes.icp.state.init", graph.import_buffer("eyes.icp.state", m_state), &initial, sizeof(initial));
    state = icp::add_icp_alignment(graph, frame, target, state, m_params.icp);
    shader::IcpState result{};
    graph.add_readback("eyes.icp.state.readback", state,
                       [&](const std::byte* data, size_t) { std::memcpy(&result, data, sizeof(result)); });
    std::vector<float> drawn_depth;
    graph.add_readback("eyes.proxy.depth.readback", drawn, [&](const std::byte* data, size_t size) {
        drawn_depth.resize(size / sizeof(float));
        std::memcpy(drawn_depth.data(), data, drawn_depth.size() * sizeof(float));
    });
    if (auto ok = graph.compile(); !ok) return ok.error();
    if (auto ok = graph.execute(); !ok) return ok.error();

    ProxyAlignment a;
    // ICP maps frame points onto the proxy drawn at `start`: Δ·camera_from_proxy = start.
    a.camera_from_proxy = glm::inverse(glm::dmat4(result.target_from_source)) * start;
    a.inliers = result.inliers;
    std::vector<double> differences;
    size_t within = 0;
    for (size_t i = 0; i < drawn_depth.size() && i < depth_mm.pixels.size(); ++i) {
        if (drawn_depth[i] <= 0) continue;
        ++a.drawn;
        const uint16_t observed = depth_mm.pixels[i];
        if (observed == 0) continue;
        const double difference = std::abs(double(observed) * 0.001 - drawn_depth[i]);
        differences.push_back(difference * 1000.0);
        within += difference < m_params.agreement_m;
    }
    a.compared = differences.size();
    a.agreement = a.compared ? double(within) / double(a.compared) : 0.0;
    a.median_difference_mm = median(differences);
    return a;
}

}  // namespace headon::eyes
