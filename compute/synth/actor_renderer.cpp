#include "compute/synth/actor_renderer.h"

#include <cstring>

#include "common/raster_interface.h"
#include "compute/common/gpu_run.h"
#include "compute/raster/raster_passes.h"

namespace headon::synth {

namespace {

struct StaticUpload {
    gpu::Buffer* buffer;
    const void* bytes;
    size_t size;
    std::string name;
};

template <class T>
StaticUpload upload_of(gpu::Buffer& buffer, const std::vector<T>& values, const std::string& name) {
    return {&buffer, values.data(), values.size() * sizeof(T), name};
}

Result<void> upload_all(gpu::Context& context, const std::vector<StaticUpload>& uploads) {
    for (const StaticUpload& u : uploads) {
        auto buffer = gpu::Buffer::create(context, {.size = std::max<size_t>(u.size, 16), .name = u.name});
        if (!buffer) return buffer.error();
        *u.buffer = std::move(*buffer);
    }
    graph::TransientPool pool(context);
    return gpu_run::run_once(context, pool, [&](graph::FrameGraph& g) {
        for (const StaticUpload& u : uploads)
            if (u.size) (void)g.add_upload(u.name + ".upload", g.import_buffer(u.name, *u.buffer), u.bytes, u.size);
    });
}

}  // namespace

Result<std::unique_ptr<ActorRenderer>> ActorRenderer::create(gpu::Context& context, const face::FaceModel& model,
                                                             const Actor& actor, const ActorGeometry& g,
                                                             const ActorTextures& textures, const Intrinsics& intrinsics) {
    std::unique_ptr<ActorRenderer> r(new ActorRenderer(context));
    r->m_model = &model;
    r->m_identity = actor.identity;
    r->m_intrinsics = intrinsics;
    auto face = face::FaceModelGpu::create(context, model);
    if (!face) return face.error();
    r->m_face = std::move(*face);

    shader::ShLighting lighting{};
    for (size_t b = 0; b < 9; ++b) lighting.coefficients[b] = glm::vec4(glm::vec3(actor.lighting[b]), 0.0f);
    const std::vector<shader::ShLighting> lighting_vector{lighting};
    std::vector<StaticUpload> uploads = {
        upload_of(r->m_atlas_uvs, g.atlas_uvs, "synth.atlas_uvs"),
        upload_of(r->m_lighting, lighting_vector, "synth.lighting"),
        upload_of(r->m_hair_triangles, g.hair.triangles, "synth.hair.triangles"),
        upload_of(r->m_hair_uvs, g.hair.uvs, "synth.hair.uvs"),
        upload_of(r->m_body_triangles, g.body.triangles, "synth.body.triangles"),
        upload_of(r->m_body_uvs, g.body.uvs, "synth.body.uvs"),
        upload_of(r->m_background_positions, g.background.positions, "synth.background.positions"),
        upload_of(r->m_background_triangles, g.background.triangles, "synth.background.triangles"),
        upload_of(r->m_background_uvs, g.background.uvs, "synth.background.uvs"),
    };
    const char* part_names[k_part_count] = {"synth.skin.triangles", "synth.mouth.triangles", "synth.eye_left.triangles",
                                            "synth.eye_right.triangles", "synth.lashes.triangles"};
    for (size_t p = 0; p < k_part_count; ++p) uploads.push_back(upload_of(r->m_part_triangles[p], g.parts[p], part_names[p]));
    if (auto ok = upload_all(context, uploads); !ok) return make_error("uploading the actor to the GPU failed: " + ok.error().reason);

    struct TextureUpload {
        raster::Texture* texture;
        const Image<glm::u8vec4>* image;
        const char* name;
    };
    for (const TextureUpload& t : {TextureUpload{&r->m_skin, &textures.skin, "synth.texture.skin"},
                                   TextureUpload{&r->m_mouth, &textures.mouth, "synth.texture.mouth"},
                                   TextureUpload{&r->m_eyes[0], &textures.eyes[0], "synth.texture.eye_left"},
                                   TextureUpload{&r->m_eyes[1], &textures.eyes[1], "synth.texture.eye_right"},
                                   TextureUpload{&r->m_lashes, &textures.lashes, "synth.texture.lashes"},
                                   TextureUpload{&r->m_body, &textures.body, "synth.texture.body"},
                                   TextureUpload{&r->m_background, &textures.background, "synth.texture.background"}}) {
        auto created = raster::Texture::create(context, *t.image, t.name);
        if (!created) return created.error();
        *t.texture = std::move(*created);
    }
    const uint32_t counts[k_mesh_count] = {
        uint32_t(g.parts[0].size()), uint32_t(g.parts[1].size()), uint32_t(g.parts[2].size()),
        uint32_t(g.parts[3].size()), uint32_t(g.parts[4].size()), uint32_t(g.hair.triangles.size()),
        uint32_t(g.body.triangles.size()), uint32_t(g.background.triangles.size())};
    uint32_t offset = 0;
    for (size_t m = 0; m < k_mesh_count; ++m) {
        r->m_offsets[m] = offset;
        r->m_counts[m] = counts[m];
        offset += counts[m];
    }
    return r;
}

Result<void> ActorRenderer::render(const FrameState& state, const FrameGeometry& frame, bool want_face_mesh,
                                   RenderedFrame& out) {
    const Intrinsics& k = m_intrinsics;
    std::vector<float> depth, normal_floats;
    graph::FrameGraph graph(&m_context, &m_pool);
    const graph::BufferHandle lighting = graph.import_buffer("synth.lighting", m_lighting);
    std::vector<raster::MeshRasterInput> meshes;
    auto mesh = [&](Mesh m, graph::BufferHandle positions, graph::BufferHandle triangles, const glm::dmat4& pose,
                    graph::BufferHandle normals, graph::BufferHandle uvs, graph::ImageHandle albedo) {
        meshes.push_back({.positions = positions,
                          .triangles = triangles,
                          .triangle_count = m_counts[size_t(m)],
                          .camera_from_model = glm::mat4(pose),
                          .triangle_offset = m_offsets[size_t(m)],
                          .normals = normals,
                          .uvs = uvs,
                          .albedo = albedo});
    };
    if (state.actor) {
        const std::vector<float> coefficients = face::pack_coefficients(*m_model, m_identity, state.expression);
        const face::FaceModelBuffers model = m_face.import(graph);
        const graph::BufferHandle c = gpu_run::upload(graph, "synth.coefficients", coefficients);
        const face::FaceMesh face = face::add_face_evaluation(graph, model, c);
        const graph::BufferHandle uvs = graph.import_buffer("synth.atlas_uvs", m_atlas_uvs);
        const glm::dmat4& head = frame.bones.head;
        auto part = [&](size_t p) { return graph.import_buffer(std::string("synth.part") + char('0' + p), m_part_triangles[p]); };
        const graph::ImageHandle skin = m_skin.import(graph);  // skin and hair shell: imported once
        mesh(Mesh::skin, face.positions, part(0), head, face.normals, uvs, skin);
        mesh(Mesh::mouth, face.positions, part(1), head, face.normals, uvs, m_mouth.import(graph));
        mesh(Mesh::eye_left, face.positions, part(2), frame.eye_poses[0], face.normals, uvs, m_eyes[0].import(graph));
        mesh(Mesh::eye_right, face.positions, part(3), frame.eye_poses[1], face.normals, uvs, m_eyes[1].import(graph));
        mesh(Mesh::lashes, face.positions, part(4), head, face.normals, uvs, m_lashes.import(graph));
        mesh(Mesh::hair, gpu_run::upload(graph, "synth.hair.positions", frame.hair_positions),
             graph.import_buffer("synth.hair.triangles", m_hair_triangles), glm::dmat4(1.0),
             gpu_run::upload(graph, "synth.hair.normals", frame.hair_normals),
             graph.import_buffer("synth.hair.uvs", m_hair_uvs), skin);
        mesh(Mesh::body, gpu_run::upload(graph, "synth.body.positions", frame.body_positions),
             graph.import_buffer("synth.body.triangles", m_body_triangles), glm::dmat4(1.0),
             gpu_run::upload(graph, "synth.body.normals", frame.body_normals),
             graph.import_buffer("synth.body.uvs", m_body_uvs), m_body.import(graph));
        if (want_face_mesh) {
            gpu_run::read_into(graph, "synth.face.positions.readback", face.positions, out.face_positions);
            gpu_run::read_into(graph, "synth.face.normals.readback", face.normals, out.face_normals);
        }
    }
    mesh(Mesh::background, graph.import_buffer("synth.background.positions", m_background_positions),
         graph.import_buffer("synth.background.triangles", m_background_triangles), glm::dmat4(1.0), {},
         graph.import_buffer("synth.background.uvs", m_background_uvs), m_background.import(graph));

    const raster::RasterTargets t =
        raster::add_mesh_raster(graph, {.intrinsics = k, .near_m = 0.05f, .lighting = lighting}, meshes);
    gpu_run::read_into(graph, "synth.colour.readback", graph.copy_image_to_new_buffer("synth.colour.copy", t.colour), out.colour);
    gpu_run::read_into(graph, "synth.depth.readback", graph.copy_image_to_new_buffer("synth.depth.copy", t.depth), depth);
    gpu_run::read_into(graph, "synth.normal.readback", graph.copy_image_to_new_buffer("synth.normal.copy", t.normal), normal_floats);
    gpu_run::read_into(graph, "synth.triangle.readback", graph.copy_image_to_new_buffer("synth.triangle.copy", t.triangle_id),
                       out.triangle);
    if (auto ok = graph.compile(); !ok) return ok;
    if (auto ok = graph.execute(); !ok) return ok;
    m_profile = graph.profile();
    out.depth = Image<float>(k.width, k.height);
    out.depth.pixels = std::move(depth);
    out.normal = Image<glm::vec4>(k.width, k.height);
    std::memcpy(out.normal.pixels.data(), normal_floats.data(), out.normal.size_bytes());
    return {};
}

}  // namespace headon::synth
