#pragma once
// Marching cubes on the GPU over the allocated blocks of a TSDF (glsl/mesh/): mesh.vertices puts
// one vertex on every grid edge that crosses the surface (so vertices are shared, the mesh welded),
// mesh.triangles emits each cube's triangles from the case table (mc_table.h). One graph, then a
// readback; triangles come in no particular order. CPU reference: mc_reference.h.
#include <vector>

#include <glm/glm.hpp>

#include "compute/tsdf/tsdf_volume.h"
#include "engine/io/mesh_file.h"

namespace headon::mesh {

struct MarchingCubesParams {
    float min_weight = 1.0f;  // corners observed fewer times count as unobserved: no surface there
};

struct ExtractedMesh {
    io::TriangleMesh mesh;            // metres, world frame of the volume; colours when it has them
    std::vector<glm::ivec4> edges;    // per vertex: owner voxel (xyz) and axis — the weld key
    shader::MeshCounters counters{};  // as the GPU counted them
};

// The GPU outputs of the passes, sized for `blocks` allocated blocks.
struct MarchingCubesOutput {
    graph::BufferHandle counters;     // shader::MeshCounters
    graph::BufferHandle positions;    // vec4 per vertex, metres
    graph::BufferHandle colours;      // RGBA8 per vertex (colour volumes only)
    graph::BufferHandle vertex_keys;  // ivec4 per vertex: owner voxel and axis
    graph::BufferHandle triangles;    // uvec4 per triangle (vertex indices)
    uint32_t max_vertices = 0, max_triangles = 0;
    bool color = false;
};

// Adds mesh.clear, mesh.vertices and mesh.triangles to a caller's graph, over `handles` (the
// volume as imported into that graph), so extraction can share a frame graph and a submission with
// fusion. `blocks`: the volume's allocated block count (its counters), which sizes the buffers; 0
// adds nothing (the output's handles are then invalid).
MarchingCubesOutput add_marching_cubes(graph::FrameGraph& graph, const tsdf::TsdfVolume& volume,
                                       const tsdf::VolumeHandles& handles, uint32_t blocks,
                                       const MarchingCubesParams& params = {});

// Host copies of an output, filled by the graph's execute(); to_mesh() then checks the counters and
// builds the mesh. Errors: more vertices or triangles than the buffers hold.
struct MarchingCubesReadback {
    std::vector<shader::MeshCounters> counters;
    std::vector<glm::vec4> positions;
    std::vector<uint32_t> colours;
    std::vector<glm::ivec4> vertex_keys;
    std::vector<glm::uvec4> triangles;
    uint32_t max_vertices = 0, max_triangles = 0;
    bool color = false;

    Result<ExtractedMesh> to_mesh() const;
};
void add_marching_cubes_readback(graph::FrameGraph& graph, const MarchingCubesOutput& output,
                                 MarchingCubesReadback& into);

// The passes and the readback in a graph of their own, executed at once.
Result<ExtractedMesh> extract_mesh(gpu::Context& context, graph::TransientPool& pool, tsdf::TsdfVolume& volume,
                                   uint32_t blocks, const MarchingCubesParams& params = {});

}  // namespace headon::mesh
