#pragma once
// Renders a synthetic actor through the frame graph (issue 4): per frame one graph with the face
// model's GPU evaluation (face.blendshapes, face.triangle_normals, face.vertex_normals) and one
// raster.mesh pass drawing every part textured and SH-lit — skin, mouth interior, the two eyeballs
// (each posed about its centre for the gaze), eyelashes, the hair shell, the body, the background
// wall — then readbacks of the colour, depth, normal and triangle-id targets (and, when asked, the
// evaluated face mesh for the ground-truth PLY).
//
// Everything constant for the actor (textures, triangle lists, UVs, the face model's buffers, the
// SH lighting) is uploaded once at creation; a frame uploads only the 153 coefficients and the
// small CPU-posed hair shell and body (actor_geometry.h).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "compute/face/blendshape_passes.h"
#include "compute/raster/texture.h"
#include "compute/synth/actor.h"
#include "compute/synth/actor_geometry.h"
#include "compute/synth/scenario.h"
#include "compute/synth/textures.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"

namespace headon::synth {

// Drawn meshes in triangle-id order: the id target holds offset[mesh] + the mesh's triangle index.
enum class Mesh : uint8_t { skin, mouth, eye_left, eye_right, lashes, hair, body, background };
inline constexpr size_t k_mesh_count = 8;

struct RenderedFrame {
    std::vector<uint32_t> colour;         // RGBA8, R in the low byte
    Image<float> depth;                   // metres, 0 = nothing
    Image<glm::vec4> normal;              // camera space
    std::vector<uint32_t> triangle;       // ids, ~0u = nothing
    std::vector<glm::vec4> face_positions, face_normals;  // head frame (only when asked)
};

// What a frame draws besides the face: CPU-posed geometry, camera frame.
struct FrameGeometry {
    BonePoses bones;
    std::array<glm::dmat4, 2> eye_poses{glm::dmat4(1.0), glm::dmat4(1.0)};  // rest head frame → camera
    std::vector<glm::vec4> hair_positions, hair_normals, body_positions, body_normals;
};

class ActorRenderer {
public:
    static Result<std::unique_ptr<ActorRenderer>> create(gpu::Context& context, const face::FaceModel& model,
                                                         const Actor& actor, const ActorGeometry& geometry,
                                                         const ActorTextures& textures, const Intrinsics& intrinsics);

    // Renders one frame; `state.actor == false` draws the background alone.
    Result<void> render(const FrameState& state, const FrameGeometry& frame, bool want_face_mesh, RenderedFrame& out);

    uint32_t offset(Mesh mesh) const { return m_offsets[size_t(mesh)]; }
    uint32_t triangle_count(Mesh mesh) const { return m_counts[size_t(mesh)]; }
    // True when a triangle id belongs to the actor (every mesh but the background).
    bool is_actor(uint32_t id) const { return id < m_offsets[size_t(Mesh::background)]; }
    const graph::Profile& last_profile() const { return m_profile; }

private:
    ActorRenderer(gpu::Context& context) : m_context(context), m_pool(context) {}
    gpu::Context& m_context;
    graph::TransientPool m_pool;
    const face::FaceModel* m_model = nullptr;
    std::vector<float> m_identity;
    Intrinsics m_intrinsics;
    face::FaceModelGpu m_face;
    gpu::Buffer m_atlas_uvs, m_lighting, m_hair_triangles, m_hair_uvs, m_body_triangles, m_body_uvs, m_background_positions,
        m_background_triangles, m_background_uvs;
    std::array<gpu::Buffer, k_part_count> m_part_triangles;
    raster::Texture m_skin, m_mouth, m_lashes, m_body, m_background;
    std::array<raster::Texture, 2> m_eyes;  // [left, right]: each eyeball its own texture (textures.h)
    std::array<uint32_t, k_mesh_count> m_offsets{}, m_counts{};
    graph::Profile m_profile;
};

}  // namespace headon::synth
