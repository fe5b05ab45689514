#pragma once
// Cleanup of an extracted surface through OpenMesh (the one mesh-processing library here, as for mesh files) before
// export: drop small connected components (sensor noise fused into floating specks), optionally
// close small holes, and compute area-weighted vertex normals.
//
// The triangles go into an OpenMesh halfedge mesh. A triangle it refuses (a complex edge or vertex,
// which marching cubes can produce where two sheets touch) is added on its own copies of its
// vertices, as OpenMesh's own importer does, so no triangle is lost; it then forms a component of one
// triangle and is dropped with the small components (counted in `non_manifold`).
#include <cstdint>

#include "engine/io/mesh_file.h"
#include "engine/util/result.h"

namespace headon::mesh {

struct MeshCleanupParams {
    uint32_t min_component_triangles = 500;  // smaller components (connected by shared vertices) are dropped
    uint32_t max_hole_edges = 0;             // boundary loops of at most this many edges are filled (0: none)
    bool normals = true;                     // area-weighted vertex normals (OpenMesh's update_vertex_normals)
};

struct MeshCleanupStats {
    uint32_t components = 0, components_dropped = 0;
    uint32_t triangles_dropped = 0, non_manifold = 0;
    uint32_t holes_filled = 0;
};

// Cleans `mesh` in place (positions, colours and triangles; normals recomputed or cleared). Vertices
// left without triangles are removed. Errors: an invalid mesh (validate_mesh).
Result<MeshCleanupStats> cleanup_mesh(io::TriangleMesh& mesh, const MeshCleanupParams& params = {});

}  // namespace headon::mesh
