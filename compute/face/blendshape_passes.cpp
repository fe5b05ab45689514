#include "compute/face/blendshape_passes.h"

#include <algorithm>
#include <cassert>
#include <cstring>

#include "common/face_interface.h"
#include "compute/common/pass_helpers.h"
#include "compute/common/gpu_run.h"

namespace headon::face {

namespace {

using passes::storage_buffers_pipeline;
using passes::write_output;

using graph::BufferHandle;
using graph::PassBuilder;
using graph::PassContext;
using graph::PassKind;

constexpr uint32_t k_axes = 3;

glm::uvec3 groups_for(uint32_t items) { return {(items + HEADON_FACE_WORKGROUP - 1) / HEADON_FACE_WORKGROUP, 1, 1}; }

// The deltas in the kernel's layout (glsl/common/face_interface.h), zero-padded to all groups.
std::vector<uint32_t> pack_deltas(const FaceModel& model) {
    const size_t n = model.vertex_count();
    std::vector<uint32_t> words(size_t(HEADON_FACE_GROUPS) * k_axes * n * 4, 0);
    auto q = [&](uint32_t target, size_t v, uint32_t axis) -> uint32_t {
        if (target >= model.target_count()) return 0;
        return uint16_t(model.deltas[target * n + v][int(axis)]);
    };
    for (uint32_t g = 0; g < HEADON_FACE_GROUPS; ++g)
        for (uint32_t axis = 0; axis < k_axes; ++axis)
            for (size_t v = 0; v < n; ++v)
                for (uint32_t k = 0; k < 4; ++k) {
                    const uint32_t t = g * HEADON_FACE_TARGETS_PER_GROUP + 2 * k;
                    words[((g * k_axes + axis) * n + v) * 4 + k] = q(t, v, axis) | (q(t + 1, v, axis) << 16);
                }
    return words;
}

}  // namespace

Result<FaceModelGpu> FaceModelGpu::create(gpu::Context& context, const FaceModel& model) {
    if (model.vertex_count() == 0 || model.triangles.empty()) return make_error("face model: the mesh is empty");
    if (model.target_count() > HEADON_FACE_MAX_TARGETS)
        return make_error("face model: " + std::to_string(model.target_count()) +
                          " morph targets, the blendshape kernel takes at most " +
                          std::to_string(HEADON_FACE_MAX_TARGETS));
    FaceModelGpu gpu;
    gpu.m_vertex_count = model.vertex_count();
    gpu.m_triangle_count = uint32_t(model.triangles.size());

    std::vector<glm::vec4> neutral;
    neutral.reserve(model.vertex_count());
    for (const glm::vec3& p : model.neutral) neutral.emplace_back(p, 1.0f);
    std::vector<float> scales(HEADON_FACE_MAX_TARGETS, 0.0f);
    std::copy(model.target_scales.begin(), model.target_scales.end(), scales.begin());
    std::vector<glm::uvec4> triangles;
    triangles.reserve(model.triangles.size());
    for (const glm::uvec3& t : model.triangles) triangles.emplace_back(t, 0u);
    VertexTriangles adjacency = build_vertex_triangles(model);
    const std::vector<uint32_t> deltas = pack_deltas(model);

    struct Upload {
        gpu::Buffer* buffer;
        const void* bytes;
        size_t size;
        const char* name;
    };
    const std::vector<Upload> uploads = {
        {&gpu.m_neutral, neutral.data(), neutral.size() * sizeof(glm::vec4), "face.model.neutral"},
        {&gpu.m_deltas, deltas.data(), deltas.size() * sizeof(uint32_t), "face.model.deltas"},
        {&gpu.m_scales, scales.data(), scales.size() * sizeof(float), "face.model.scales"},
        {&gpu.m_triangles, triangles.data(), triangles.size() * sizeof(glm::uvec4), "face.model.triangles"},
        {&gpu.m_vertex_triangles, adjacency.ranges.data(), adjacency.ranges.size() * sizeof(glm::uvec2),
         "face.model.vertex_triangles"},
        {&gpu.m_adjacent, adjacency.triangles.data(), adjacency.triangles.size() * sizeof(uint32_t),
         "face.model.adjacent"},
    };
    for (const Upload& u : uploads) {
        auto buffer = gpu::Buffer::create(context, {.size = u.size, .name = u.name});
        if (!buffer) return buffer.error();
        *u.buffer = std::move(*buffer);
    }
    // A pool of its own, so the staging memory (~30 MB) goes when the upload is done.
    graph::TransientPool pool(context);
    auto uploaded = gpu_run::run_once(context, pool, [&](graph::FrameGraph& g) {
        for (const Upload& u : uploads) {
            BufferHandle handle = g.import_buffer(u.name, *u.buffer);
            (void)g.add_upload(std::string(u.name) + ".upload", handle, u.bytes, u.size);
        }
    });
    if (!uploaded) return make_error("face model: upload failed: " + uploaded.error().reason, uploaded.error().vk_result);
    return gpu;
}

FaceModelBuffers FaceModelGpu::import(graph::FrameGraph& graph) {
    return {.neutral = graph.import_buffer("face.model.neutral", m_neutral),
            .deltas = graph.import_buffer("face.model.deltas", m_deltas),
            .scales = graph.import_buffer("face.model.scales", m_scales),
            .triangles = graph.import_buffer("face.model.triangles", m_triangles),
            .vertex_triangles = graph.import_buffer("face.model.vertex_triangles", m_vertex_triangles),
            .adjacent = graph.import_buffer("face.model.adjacent", m_adjacent),
            .vertex_count = m_vertex_count,
            .triangle_count = m_triangle_count};
}

std::vector<float> pack_coefficients(const FaceModel& model, std::span<const float> identity,
                                     std::span<const float> expression) {
    assert(identity.size() <= model.identity_count && expression.size() <= model.expression_count);
    std::vector<float> out(HEADON_FACE_MAX_TARGETS, 0.0f);
    // Clamped as well, so that a release build never writes another block's slots.
    std::copy_n(identity.begin(), std::min<size_t>(identity.size(), model.identity_count), out.begin());
    std::copy_n(expression.begin(), std::min<size_t>(expression.size(), model.expression_count),
                out.begin() + model.identity_count);
    return out;
}

namespace {

// face/blendshapes and face/blendshapes_window: the same bindings, `base` the neutral mesh or the
// window's base mesh.
BufferHandle add_blendshape_pass(graph::FrameGraph& graph, const FaceModelBuffers& model, const char* shader,
                                 const char* name, BufferHandle base, BufferHandle coefficients, uint32_t first_group,
                                 BufferHandle into) {
    shader::BlendshapePush push{};
    push.vertex_count = model.vertex_count;
    push.first_group = first_group;
    const gpu::ComputePipeline* pipeline = graph.compute_pipeline(storage_buffers_pipeline(shader, 5, sizeof(push)));
    struct Data {
        BufferHandle base, deltas, coefficients, scales, out;
    };
    return graph
        .add_pass<Data>(
            name, PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.base = b.read(base);
                d.deltas = b.read(model.deltas);
                d.coefficients = b.read(coefficients);
                d.scales = b.read(model.scales);
                d.out = write_output(b, into, VkDeviceSize(model.vertex_count) * 16, "face.positions");
            },
            [pipeline, push](const Data& d, PassContext& ctx) {
                ctx.dispatch(pipeline, {d.base, d.deltas, d.coefficients, d.scales, d.out}, push,
                             groups_for(push.vertex_count));
            })
        .out;
}

}  // namespace

BufferHandle add_blendshapes(graph::FrameGraph& graph, const FaceModelBuffers& model, BufferHandle coefficients,
                             BufferHandle into) {
    return add_blendshape_pass(graph, model, "face/blendshapes", "face.blendshapes", model.neutral, coefficients, 0, into);
}

BufferHandle add_blendshapes_window(graph::FrameGraph& graph, const FaceModelBuffers& model, BufferHandle base,
                                    BufferHandle coefficients, uint32_t first_group, BufferHandle into) {
    return add_blendshape_pass(graph, model, "face/blendshapes_window", "face.blendshapes_window", base, coefficients,
                               first_group, into);
}

BufferHandle add_triangle_normals(graph::FrameGraph& graph, const FaceModelBuffers& model, BufferHandle positions) {
    shader::FaceTrianglePush push{};
    push.triangle_count = model.triangle_count;
    const gpu::ComputePipeline* pipeline =
        graph.compute_pipeline(storage_buffers_pipeline("face/triangle_normals", 3, sizeof(push)));
    struct Data {
        BufferHandle positions, triangles, out;
    };
    return graph
        .add_pass<Data>(
            "face.triangle_normals", PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.positions = b.read(positions);
                d.triangles = b.read(model.triangles);
                d.out = b.write(b.create_buffer(
                    {.size = VkDeviceSize(model.triangle_count) * 16, .name = "face.triangle_normals"}));
            },
            [pipeline, push](const Data& d, PassContext& ctx) {
                ctx.dispatch(pipeline, {d.positions, d.triangles, d.out}, push, groups_for(push.triangle_count));
            })
        .out;
}

BufferHandle add_vertex_normals(graph::FrameGraph& graph, const FaceModelBuffers& model, BufferHandle triangle_normals,
                                BufferHandle into) {
    shader::FaceNormalPush push{};
    push.vertex_count = model.vertex_count;
    const gpu::ComputePipeline* pipeline =
        graph.compute_pipeline(storage_buffers_pipeline("face/vertex_normals", 4, sizeof(push)));
    struct Data {
        BufferHandle ranges, adjacent, triangle_normals, out;
    };
    return graph
        .add_pass<Data>(
            "face.vertex_normals", PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.ranges = b.read(model.vertex_triangles);
                d.adjacent = b.read(model.adjacent);
                d.triangle_normals = b.read(triangle_normals);
                d.out = write_output(b, into, VkDeviceSize(model.vertex_count) * 16, "face.normals");
            },
            [pipeline, push](const Data& d, PassContext& ctx) {
                ctx.dispatch(pipeline, {d.ranges, d.adjacent, d.triangle_normals, d.out}, push,
                             groups_for(push.vertex_count));
            })
        .out;
}

FaceMesh add_face_evaluation(graph::FrameGraph& graph, const FaceModelBuffers& model, BufferHandle coefficients,
                             const FaceMesh& into) {
    FaceMesh mesh;
    mesh.positions = add_blendshapes(graph, model, coefficients, into.positions);
    mesh.normals = add_vertex_normals(graph, model, add_triangle_normals(graph, model, mesh.positions), into.normals);
    return mesh;
}

}  // namespace headon::face
