#pragma once
// Triangle meshes on disk: PLY through OpenMesh's reader and writer (the one mesh library
// here), and glTF 2.0 binary through tinygltf for viewers.
//
// OpenMesh's IO normally fills a halfedge mesh, which refuses non-manifold triangles (its importer
// then silently copies vertices), so a file would not round-trip index for index. Here OpenMesh's
// PLY reader and writer talk to a flat triangle list through its BaseImporter/BaseExporter
// interfaces instead: vertex i of the file is positions[i], triangle t is triangles[t], whatever the
// topology (marching-cubes output and the synthetic actor's multi-part mesh are not always
// manifold).
//
// Writing is atomic (the whole file is built in memory, then written to PATH.tmp and renamed), so a
// failed or interrupted write leaves the previous file. Every error names the file.
// Not thread-safe in OpenMesh itself (its IO manager is a singleton); calls here are serialised.
#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

#include "engine/util/result.h"

namespace headon::io {

struct TriangleMesh {
    std::vector<glm::vec3> positions;  // metres
    std::vector<glm::vec3> normals;    // optional: empty or one per vertex
    std::vector<glm::u8vec3> colors;   // optional: empty or one per vertex (RGB)
    std::vector<glm::uvec3> triangles;
};

// Checks the invariants above (attribute counts, indices in range); the error says which.
Result<void> validate_mesh(const TriangleMesh& mesh);

// Binary little-endian PLY: x y z float, then nx ny nz float and red green blue uchar when present,
// faces as `list uchar int vertex_indices`.
Result<void> write_ply(const std::filesystem::path& path, const TriangleMesh& mesh);

// Reads binary (either endianness) or ASCII PLY with triangle faces. Errors: missing file, not a
// PLY file, truncated data, faces that are not triangles or index missing vertices.
Result<TriangleMesh> read_ply(const std::filesystem::path& path);

// glTF 2.0 binary: one mesh, one triangle primitive (POSITION, NORMAL and COLOR_0 when present,
// u32 indices), re-read and checked before it is renamed into place.
Result<void> write_glb(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace headon::io
