#include "compute/raster/static_mesh.h"

namespace headon::raster {

Result<StaticMesh> StaticMesh::create(gpu::Context& context, const io::TriangleMesh& mesh, const std::string& name) {
    if (mesh.triangles.empty()) return make_error("the proxy mesh has no triangles");
    StaticMesh out;
    out.m_name = name;
    for (const glm::vec3& p : mesh.positions) out.m_position_data.emplace_back(p, 1.0f);
    for (const glm::uvec3& t : mesh.triangles) out.m_triangle_data.emplace_back(t, 0u);
    auto positions = gpu::Buffer::create(
        context, {.size = out.m_position_data.size() * sizeof(glm::vec4), .name = name + ".positions"});
    if (!positions) return positions.error();
    auto triangles = gpu::Buffer::create(
        context, {.size = out.m_triangle_data.size() * sizeof(glm::uvec4), .name = name + ".triangles"});
    if (!triangles) return triangles.error();
    out.m_positions = std::move(*positions);
    out.m_triangles = std::move(*triangles);
    return out;
}

MeshRasterInput StaticMesh::import(graph::FrameGraph& graph, const glm::mat4& camera_from_model) {
    graph::BufferHandle positions = graph.import_buffer(m_name + ".positions", m_positions);
    graph::BufferHandle triangles = graph.import_buffer(m_name + ".triangles", m_triangles);
    if (!m_uploaded) {
        positions = graph.add_upload(m_name + ".positions.upload", positions, m_position_data.data(),
                                     m_position_data.size() * sizeof(glm::vec4));
        triangles = graph.add_upload(m_name + ".triangles.upload", triangles, m_triangle_data.data(),
                                     m_triangle_data.size() * sizeof(glm::uvec4));
        m_uploaded = true;
    }
    return {positions, triangles, triangle_count(), camera_from_model, 0, {}};
}

}  // namespace headon::raster
