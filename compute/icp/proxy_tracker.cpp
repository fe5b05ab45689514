#include "compute/icp/proxy_tracker.h"

#include <cmath>
#include <cstring>

#include "compute/depth/depth_passes.h"
#include "compute/depth/depth_upload.h"
#include "compute/icp/icp_passes.h"
#include "common/raster_interface.h"
#include "compute/raster/raster_passes.h"
#include "engine/graph/frame_graph.h"
#include "engine/util/statistics.h"

namespace headon::icp {


ProxyTracker::ProxyTracker(gpu::Context& context, const Intrinsics& intrinsics, const ProxyTrackerParams& params)
    : m_context(context), m_intrinsics(intrinsics), m_params(params), m_pool(context) {}

Result<std::unique_ptr<ProxyTracker>> ProxyTracker::create(gpu::Context& context, const Intrinsics& intrinsics,
                                                           const io::TriangleMesh& proxy, const ProxyTrackerParams& params,
                                                           const ProxyTexture* texture) {
    if (auto ok = depth::validate(params.depth, intrinsics); !ok) return ok.error();
    if (params.depth.levels > int(params.icp.iterations.size()))
        return make_error("proxy tracking: levels must be between 1 and " + std::to_string(params.icp.iterations.size()));
    auto mesh = raster::StaticMesh::create(context, proxy, "proxy.mesh");
    if (!mesh) return mesh.error();
    std::unique_ptr<ProxyTracker> t(new ProxyTracker(context, intrinsics, params));
    t->m_proxy = std::move(*mesh);
    if (texture) {
        if (texture->uvs.size() != proxy.positions.size())
            return make_error("proxy tracking: " + std::to_string(texture->uvs.size()) + " texture coordinates for " +
                              std::to_string(proxy.positions.size()) + " vertices");
        auto made = raster::Texture::create(context, texture->albedo, "proxy.albedo");
        if (!made) return made.error();
        t->m_texture = std::move(*made);
        t->m_uvs = texture->uvs;
    }
    auto state = gpu::Buffer::create(context, {.size = sizeof(shader::IcpState), .name = "proxy.icp.state"});
    if (!state) return state.error();
    t->m_state = std::move(*state);
    return t;
}

namespace {

graph::BufferHandle draw_proxy_depth(graph::FrameGraph& graph, raster::StaticMesh& proxy, const Intrinsics& k,
                                     const glm::dmat4& camera_from_proxy) {
    raster::RasterTargets targets =
        raster::add_mesh_raster(graph, {k, 0.05f}, proxy.import(graph, glm::mat4(camera_from_proxy)));
    return graph.copy_image_to_new_buffer("proxy.mesh.depth", targets.depth);
}

}  // namespace

Result<Image<float>> ProxyTracker::draw_depth(const glm::dmat4& camera_from_proxy) {
    Image<float> out(m_intrinsics.width, m_intrinsics.height);
    graph::FrameGraph graph(&m_context, &m_pool);
    graph::BufferHandle drawn = draw_proxy_depth(graph, *m_proxy, m_intrinsics, camera_from_proxy);
    graph.add_readback("proxy.mesh.depth.readback", drawn, [&](const std::byte* data, size_t size) {
        std::memcpy(out.pixels.data(), data, std::min(size, out.pixels.size() * sizeof(float)));
    });
    if (auto ok = graph.compile(); !ok) return ok.error();
    if (auto ok = graph.execute(); !ok) return ok.error();
    return out;
}

Result<ProxyAlignment> ProxyTracker::align(const Image<uint16_t>& depth_mm, const glm::dmat4& start,
                                           const Image<glm::u8vec3>* color) {
    const bool photometric = m_texture && color && m_params.icp.method == Method::hybrid;
    IcpParams icp = m_params.icp;
    if (!photometric) icp.method = Method::point_to_plane;
    graph::FrameGraph graph(&m_context, &m_pool);
    auto uploaded = depth::add_frame_upload(graph, m_intrinsics, depth_mm, color, photometric, "proxy tracking", "proxy");
    if (!uploaded) return uploaded.error();
    depth::DepthPyramid frame = depth::add_depth_preprocessing(graph, *uploaded, m_params.depth);

    // The proxy seen from the starting pose, as a pyramid ICP can align to (as ModelTracker does
    // with its ray cast); with colour, its intensity too.
    graph::BufferHandle drawn, intensity;
    if (photometric) {
        raster::MeshRasterInput mesh = m_proxy->import(graph, glm::mat4(start));
        mesh.uvs = graph.upload_new_buffer("proxy.uvs", m_uvs.data(), m_uvs.size() * sizeof(glm::vec2));
        mesh.albedo = m_texture->import(graph);
        shader::ShLighting unlit{};
        unlit.coefficients[0] = glm::vec4(glm::vec3(1.0f / 0.282095f), 0.0f);  // Y₀₀ · c₀ = 1 for every normal
        raster::RasterView view{m_intrinsics, 0.05f};
        view.lighting = graph.upload_new_buffer("proxy.lighting", &unlit, sizeof(unlit));
        raster::RasterTargets targets = raster::add_mesh_raster(graph, view, mesh);
        drawn = graph.copy_image_to_new_buffer("proxy.mesh.depth", targets.depth);
        intensity = depth::add_intensity(graph, graph.copy_image_to_new_buffer("proxy.mesh.colour", targets.colour), m_intrinsics);
    } else {
        drawn = draw_proxy_depth(graph, *m_proxy, m_intrinsics, start);
    }
    depth::DepthPyramid target;
    auto gradient = [&](graph::BufferHandle i, const Intrinsics& k, int level) {
        return photometric ? depth::add_gradient(graph, i, k, level) : graph::BufferHandle{};
    };
    target.levels.push_back({m_intrinsics, drawn, depth::add_vertex_normal(graph, drawn, m_intrinsics, 0, m_params.depth),
                             intensity, gradient(intensity, m_intrinsics, 0)});
    for (int level = 1; level < m_params.depth.levels; ++level) {
        const depth::PyramidLevel& fine = target.levels.back();
        const Intrinsics k = m_intrinsics.at_level(level);
        graph::BufferHandle d = depth::add_downsample(graph, fine.depth, fine.intrinsics, level, m_params.depth);
        graph::BufferHandle i =
            photometric ? depth::add_intensity_downsample(graph, fine.intensity, fine.intrinsics, level) : graph::BufferHandle{};
        target.levels.push_back({k, d, depth::add_vertex_normal(graph, d, k, level, m_params.depth), i, gradient(i, k, level)});
    }
    const shader::IcpState initial = icp::make_state(glm::mat4(1.0f));
    graph::BufferHandle state =
        graph.add_upload("proxy.icp.state.init", graph.import_buffer("proxy.icp.state", m_state), &initial, sizeof(initial));
    state = icp::add_icp_alignment(graph, frame, target, state, icp);
    shader::IcpState result{};
    graph.add_readback("proxy.icp.state.readback", state,
                       [&](const std::byte* data, size_t) { std::memcpy(&result, data, sizeof(result)); });
    std::vector<float> drawn_depth;
    graph.add_readback("proxy.mesh.depth.readback", drawn, [&](const std::byte* data, size_t size) {
        drawn_depth.resize(size / sizeof(float));
        std::memcpy(drawn_depth.data(), data, drawn_depth.size() * sizeof(float));
    });
    if (auto ok = graph.compile(); !ok) return ok.error();
    if (auto ok = graph.execute(); !ok) return ok.error();

    ProxyAlignment a;
    // ICP maps frame points onto the proxy drawn at `start`: Δ·camera_from_proxy = start.
    a.camera_from_proxy = glm::inverse(glm::dmat4(result.target_from_source)) * start;
    a.inliers = result.inliers;
    a.steps = result.steps;
    a.rejected_steps = result.rejected_steps;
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

}  // namespace headon::icp
