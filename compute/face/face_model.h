#pragma once
// The parametric face model at run time: the ICT Face Model Light converted once into the
// engine's units and axes (docs/formats.md, "face_model.glb"). Plain data, filled by
// load_face_model (face_model_file.h) or by the converter (ict_convert.h).
//
// The model is linear:  v = neutral + Σ_i id_i Δ_i + Σ_j ex_j Δ_j  with 100 identity modes
// (id ~ N(0, 1)) and 53 ARKit-style expressions (ex in [0, 1]). Coordinates are metres in OpenCV
// camera axes (x right, y down, z forward): the face looks toward −z.
//
// Two vertex index spaces:
// - model vertices 0 … model_vertex_count−1 are the ICT vertices in the OBJ files' order, so
//   landmark indices and region ranges from the ICT README apply unchanged;
// - render vertices (everything per-vertex here: neutral, uvs, deltas, triangles) are the model
//   vertices followed by copies of the model vertices that lie on a UV seam, one per extra UV.
//   source_vertex[r] names the model vertex of render vertex r (the identity below
//   model_vertex_count). Copies carry identical positions and deltas, and normals are accumulated
//   over the model vertex, so shading is continuous across seams.
//
// Deltas are quantised: component c of target t at render vertex r is
//   target_scales[t] · max(q / 32767, −1),  q = deltas[t · vertex_count() + r][c]  (int16),
// i.e. GLSL's unpackSnorm2x16 scaled per target; docs/formats.md states the error bound.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

namespace headon::face {

// A named part of the mesh, as half-open index ranges [begin, end).
struct FaceRegion {
    std::string name;   // "face", "head_and_neck", "mouth_socket", "eye_socket_left", ...
    std::string group;  // "topology" (a partition of the mesh), "face_area", "eyeball", "teeth"
    uint32_t vertex_begin = 0, vertex_end = 0;      // model vertices
    uint32_t polygon_begin = 0, polygon_end = 0;    // OBJ polygons
    uint32_t triangle_begin = 0, triangle_end = 0;  // triangles (the polygons' fans)
};

// Landmark vertex indices (model vertices), from the ICT README's "Facial Landmarks".
struct FaceLandmarks {
    std::vector<uint32_t> multi_pie_68;            // iBUG / Multi-PIE 68-point order
    std::vector<uint32_t> jawline_right;           // substitutes for points 0–7 in non-frontal views
    std::vector<uint32_t> jawline_left;            // substitutes for points 9–16
    std::vector<uint32_t> jawline_right_extended;  // supersets of the two above
    std::vector<uint32_t> jawline_left_extended;
    std::vector<uint32_t> rigid;                   // indices into multi_pie_68 of rigid points
};

struct FaceModel {
    uint32_t model_vertex_count = 0;
    uint32_t polygon_count = 0;             // in the OBJ files (quads and a few triangles)
    std::vector<uint32_t> source_vertex;    // per render vertex
    std::vector<glm::vec3> neutral;         // per render vertex, metres
    std::vector<glm::vec2> uvs;             // per render vertex, glTF convention (origin top left)
    std::vector<glm::uvec3> triangles;      // render vertices; counter-clockwise seen from outside
    uint32_t identity_count = 0;
    uint32_t expression_count = 0;
    std::vector<std::string> target_names;  // identity000…, then the expressions
    std::vector<float> target_scales;       // metres, per target
    std::vector<glm::i16vec3> deltas;       // [target · vertex_count() + render vertex]
    std::vector<FaceRegion> regions;
    FaceLandmarks landmarks;
    // ICT's vertex sets from vertex_indices.json: "fitting", "rigid", "laplacian_rigid".
    std::map<std::string, std::vector<uint32_t>> vertex_sets;
    // model = ict_to_model · (x, y, z, 1) of the ICT files (centimetres, y up, +z toward viewer).
    glm::dmat4 ict_to_model{1.0};

    uint32_t vertex_count() const { return uint32_t(neutral.size()); }
    uint32_t target_count() const { return identity_count + expression_count; }
    // The dequantised delta of `target` at render vertex `vertex`, in metres.
    glm::dvec3 delta(uint32_t target, uint32_t vertex) const;
    const FaceRegion* region(std::string_view name) const;
    // The model vertices of a region, in order; empty when there is no such region.
    std::vector<uint32_t> region_vertices(std::string_view name) const;
    // Index of a target by name, or −1.
    int target_index(std::string_view name) const;
};

// Dequantisation shared by the model, the converter and the CPU reference (see the header).
inline double dequantise(int16_t q, float scale) {
    double n = double(q) / 32767.0;
    return double(scale) * (n < -1.0 ? -1.0 : n);
}

// Where each render vertex's normal comes from: the triangles around its model vertex, as CSR
// (vertex r's triangles are triangles[ranges[r].x … ranges[r].x + ranges[r].y)). Seam copies
// share their model vertex's list. Built on the CPU at load, so the GPU sums without atomics.
struct VertexTriangles {
    std::vector<glm::uvec2> ranges;   // per render vertex: (first, count)
    std::vector<uint32_t> triangles;  // triangle indices, per model vertex in ascending order
};
VertexTriangles build_vertex_triangles(const FaceModel& model);

}  // namespace headon::face
