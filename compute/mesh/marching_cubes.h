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

// `blocks`: the volume's allocated block count (its counters), which sizes the buffers. Errors:
// more vertices or triangles than the buffers hold, a GPU failure.
Result<ExtractedMesh> extract_mesh(gpu::Context& context, graph::TransientPool& pool, tsdf::TsdfVolume& volume,
                                   uint32_t blocks, const MarchingCubesParams& params = {});

}  // namespace headon::mesh
