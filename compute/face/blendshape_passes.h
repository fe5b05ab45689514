#pragma once
// The face model on the GPU: blendshape evaluation and vertex normals as frame-graph passes.
//
//   face.blendshapes        positions = neutral + Σ_t c_t Δ_t       (one vertex per invocation)
//   face.triangle_normals   n_t = cross(b − a, c − a) per triangle   (area-weighted)
//   face.vertex_normals     n_v = normalize(Σ n_t over the triangles of v's model vertex)
//
// Same algorithm as blendshape_reference.h, in float. The normals need no atomics: each vertex
// gathers its triangles through a CSR list built on the CPU at load (build_vertex_triangles).
// (Scattering each triangle's normal into per-corner CSR slots instead, so that the vertex pass
// reads contiguously, measured no faster on lavapipe: 1.18 against 1.06 ms for both passes.)
//
// Coefficients are a buffer of HEADON_FACE_MAX_TARGETS floats in target order — identity modes,
// then expressions (FaceModel::target_names), zero beyond target_count() — so that a solver on
// the GPU can write them in place; pack_coefficients builds one on the CPU.
// Outputs are vec4 per render vertex: positions (xyz metres, w = 1), normals (xyz, w = 0).
#include <cstdint>
#include <span>
#include <vector>

#include "compute/face/face_model.h"
#include "engine/gpu/resources.h"
#include "engine/graph/frame_graph.h"

namespace headon::face {

// Handles of a FaceModelGpu imported into one frame graph.
struct FaceModelBuffers {
    graph::BufferHandle neutral;           // vec4 per render vertex
    graph::BufferHandle deltas;            // glsl/common/face_interface.h layout
    graph::BufferHandle scales;            // HEADON_FACE_MAX_TARGETS floats
    graph::BufferHandle triangles;         // uvec4 (a, b, c, 0)
    graph::BufferHandle vertex_triangles;  // uvec2 (first, count) per render vertex
    graph::BufferHandle adjacent;          // triangle indices (FaceModel's VertexTriangles)
    uint32_t vertex_count = 0, triangle_count = 0;
};

// The model's constant buffers, uploaded once at creation (a one-off graph run), then imported
// read-only into every frame.
class FaceModelGpu {
public:
    // Errors: more than HEADON_FACE_MAX_TARGETS targets, an empty model, a failed allocation or upload.
    static Result<FaceModelGpu> create(gpu::Context& context, const FaceModel& model);
    FaceModelBuffers import(graph::FrameGraph& graph);
    uint32_t vertex_count() const { return m_vertex_count; }
    uint32_t triangle_count() const { return m_triangle_count; }

private:
    gpu::Buffer m_neutral, m_deltas, m_scales, m_triangles, m_vertex_triangles, m_adjacent;
    uint32_t m_vertex_count = 0, m_triangle_count = 0;
};

struct FaceMesh {
    graph::BufferHandle positions, normals;
};

// HEADON_FACE_MAX_TARGETS floats: identity, then expression coefficients, zero-padded. Missing
// trailing coefficients are 0; extra ones are a caller's error (asserted, and dropped).
std::vector<float> pack_coefficients(const FaceModel& model, std::span<const float> identity,
                                     std::span<const float> expression);

// The single passes; `into` (optional) is a persistent buffer to write instead of a transient.
graph::BufferHandle add_blendshapes(graph::FrameGraph& graph, const FaceModelBuffers& model,
                                    graph::BufferHandle coefficients, graph::BufferHandle into = {});
// base + the HEADON_FACE_WINDOW_GROUPS target groups from first_group on: with `base` the model at
// the targets before the window (add_blendshapes of coefficients zeroed from 8·first_group on), the
// same mesh as add_blendshapes of all of `coefficients`, for fewer loads (a tracker's fixed identity).
graph::BufferHandle add_blendshapes_window(graph::FrameGraph& graph, const FaceModelBuffers& model,
                                           graph::BufferHandle base, graph::BufferHandle coefficients,
                                           uint32_t first_group, graph::BufferHandle into = {});
// The triangle normals: triangle_count vec4 (xyz unnormalised, length = 2 · area).
graph::BufferHandle add_triangle_normals(graph::FrameGraph& graph, const FaceModelBuffers& model,
                                         graph::BufferHandle positions);
graph::BufferHandle add_vertex_normals(graph::FrameGraph& graph, const FaceModelBuffers& model,
                                       graph::BufferHandle triangle_normals, graph::BufferHandle into = {});

// All three: the deformed mesh for `coefficients`.
FaceMesh add_face_evaluation(graph::FrameGraph& graph, const FaceModelBuffers& model, graph::BufferHandle coefficients,
                             const FaceMesh& into = {});

}  // namespace headon::face
