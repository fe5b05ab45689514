#pragma once
// Wavefront OBJ polygon meshes read through OpenMesh, the one mesh library here.
//
// The result keeps the file's order exactly: vertex i is the file's i-th `v` line and polygon p
// its p-th `f` line, with the corners in the order the line lists them, so that index-based data
// defined against the file (landmark vertex indices, region ranges) stays valid. Positions are
// what OpenMesh parses: single precision, widened to double (the files print ~6 significant
// digits, so nothing is lost). Texture coordinates are per corner, because OBJ lets a vertex have
// a different `vt` in each polygon (UV seams).
//
// OpenMesh's own warnings (missing material files, ...) are silenced; every failure comes back as
// an Error that names the file. Not thread-safe: OpenMesh's reader keeps global state.
#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

#include "engine/util/result.h"

namespace headon::io {

struct PolygonMesh {
    std::vector<glm::dvec3> positions;      // per vertex, file order
    std::vector<uint32_t> polygon_offsets;  // polygon p owns corners [offsets[p], offsets[p+1])
    std::vector<uint32_t> corner_vertices;  // vertex index of each corner
    std::vector<glm::vec2> corner_uvs;      // per corner; empty unless ObjReadOptions::uvs

    uint32_t vertex_count() const { return uint32_t(positions.size()); }
    uint32_t polygon_count() const { return polygon_offsets.empty() ? 0 : uint32_t(polygon_offsets.size() - 1); }
};

struct ObjReadOptions {
    bool uvs = false;  // read `vt` per corner (an error if the file has polygons without them)
};

// Errors: missing or unreadable file, OpenMesh refusing it, no vertices, polygons that OpenMesh
// could not add in file order (non-manifold input), missing UVs when asked for.
Result<PolygonMesh> read_obj(const std::filesystem::path& path, const ObjReadOptions& options = {});

}  // namespace headon::io
