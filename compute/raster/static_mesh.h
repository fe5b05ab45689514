#pragma once
// A mesh that does not change (a fused proxy) kept on the GPU for the raster pass: vec4 positions
// and uvec4 triangles in persistent buffers, uploaded by the first graph that imports them, so
// drawing it in frame after frame uploads nothing more.
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "compute/raster/raster_passes.h"
#include "engine/gpu/resources.h"
#include "engine/io/mesh_file.h"

namespace headon::raster {

class StaticMesh {
public:
    // Errors: a mesh without triangles, a failed allocation. `name` prefixes the buffers' names.
    static Result<StaticMesh> create(gpu::Context& context, const io::TriangleMesh& mesh, const std::string& name);
    // The mesh in `graph` at `camera_from_model`; the first call adds the uploads.
    MeshRasterInput import(graph::FrameGraph& graph, const glm::mat4& camera_from_model);
    uint32_t triangle_count() const { return uint32_t(m_triangle_data.size()); }

private:
    std::string m_name;
    gpu::Buffer m_positions, m_triangles;
    std::vector<glm::vec4> m_position_data;  // kept until the upload has been recorded
    std::vector<glm::uvec4> m_triangle_data;
    bool m_uploaded = false;
};

}  // namespace headon::raster
