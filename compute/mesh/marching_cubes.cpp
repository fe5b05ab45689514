#include "compute/mesh/marching_cubes.h"

#include <algorithm>

#include "compute/common/gpu_run.h"
#include "compute/common/pass_helpers.h"
#include "compute/mesh/mc_table.h"

namespace headon::mesh {

namespace {

using graph::Access;
using graph::BufferHandle;
using graph::PassBuilder;
using graph::PassContext;
using graph::PassKind;

struct Clear {
    BufferHandle counters, surface;
};
struct Vertices {
    BufferHandle keys, values, tsdf_counters, blocks, voxels, colours, counters, edge_vertex, positions, vertex_colours,
        vertex_keys, neighbours, surface;
};
struct Triangles {
    BufferHandle keys, values, tsdf_counters, blocks, voxels, table, counters, edge_vertex, triangles, neighbours, surface;
};

}  // namespace

Result<ExtractedMesh> extract_mesh(gpu::Context& context, graph::TransientPool& pool, tsdf::TsdfVolume& volume,
                                   uint32_t blocks, const MarchingCubesParams& params) {
    blocks = std::min(blocks, volume.params().max_blocks);
    ExtractedMesh out;
    if (blocks == 0) return out;
    const bool color = volume.params().color;
    // A surface crossing a block meets about 8² of its 8³ voxels, three edges each at most.
    const uint32_t max_vertices = std::max<uint32_t>(blocks * 512u, 1024u);
    const uint32_t max_triangles = 2u * max_vertices;
    shader::MeshPush push{};
    push.voxel_size = volume.params().voxel_size_m;
    push.min_weight = params.min_weight;
    push.slot_mask = volume.slots() - 1;
    push.invocations = tsdf::k_strided_invocations;
    push.max_vertices = max_vertices;
    push.max_triangles = max_triangles;
    push.flags = color ? 1u : 0u;
    push.max_blocks_hint = volume.params().max_blocks;
    const auto& table = mc_table();
    std::vector<glm::vec4> positions;
    std::vector<uint32_t> colours;
    std::vector<glm::uvec4> triangles;
    std::vector<shader::MeshCounters> counters;
    auto ok = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
        tsdf::VolumeHandles v = volume.import(graph);
        gpu::ComputePipelineDesc vertices_desc = passes::storage_buffers_pipeline("mesh/mc_vertices", 13, sizeof(push));
        vertices_desc.specialization = {color ? 1u : 0u};
        const gpu::ComputePipeline* vertices_pipeline = graph.compute_pipeline(vertices_desc);
        const gpu::ComputePipeline* triangles_pipeline =
            graph.compute_pipeline(passes::storage_buffers_pipeline("mesh/mc_triangles", 11, sizeof(push)));
        BufferHandle table_buffer = graph.upload_new_buffer("mesh.table", table.data(), table.size() * 4);
        const auto& clear = graph.add_pass<Clear>(
            "mesh.clear", PassKind::transfer,
            [&](PassBuilder& b, Clear& d) {
                d.counters = b.write(b.create_buffer({.size = 16, .name = "mesh.counters"}), Access::transfer_write);
                d.surface = b.write(b.create_buffer({.size = uint64_t(blocks) * 4, .name = "mesh.surface"}),
                                    Access::transfer_write);
            },
            [](const Clear& d, PassContext& ctx) {
                ctx.fill_buffer(d.counters, 0);
                ctx.fill_buffer(d.surface, 0);
            });
        const auto& vx = graph.add_pass<Vertices>(
            "mesh.vertices", PassKind::compute,
            [&](PassBuilder& b, Vertices& d) {
                d.keys = b.read(v.keys);
                d.values = b.read(v.values);
                d.tsdf_counters = b.read(v.counters);
                d.blocks = b.read(v.blocks);
                d.voxels = b.read(v.voxels);
                d.colours = b.read(v.colours);
                d.counters = b.write(clear.counters, Access::storage_read_write);
                d.edge_vertex = b.write(b.create_buffer({.size = uint64_t(blocks) * 512 * 3 * 4, .name = "mesh.edge_vertex"}));
                d.positions = b.write(b.create_buffer({.size = uint64_t(max_vertices) * 16, .name = "mesh.positions"}));
                d.vertex_colours = b.write(b.create_buffer({.size = uint64_t(max_vertices) * 4, .name = "mesh.colours"}));
                d.vertex_keys = b.write(b.create_buffer({.size = uint64_t(max_vertices) * 16, .name = "mesh.vertex_keys"}));
                d.neighbours = b.write(b.create_buffer({.size = uint64_t(blocks) * 8 * 4, .name = "mesh.neighbours"}));
                d.surface = b.write(clear.surface, Access::storage_read_write);
            },
            [vertices_pipeline, push](const Vertices& d, PassContext& ctx) {
                ctx.dispatch(vertices_pipeline,
                             {d.keys, d.values, d.tsdf_counters, d.blocks, d.voxels, d.colours, d.counters, d.edge_vertex,
                              d.positions, d.vertex_colours, d.vertex_keys, d.neighbours, d.surface},
                             push, {tsdf::k_strided_groups, 1, 1});
            });
        const auto& tr = graph.add_pass<Triangles>(
            "mesh.triangles", PassKind::compute,
            [&](PassBuilder& b, Triangles& d) {
                d.keys = b.read(v.keys);
                d.values = b.read(v.values);
                d.tsdf_counters = b.read(v.counters);
                d.blocks = b.read(v.blocks);
                d.voxels = b.read(v.voxels);
                d.table = b.read(table_buffer);
                d.counters = b.write(vx.counters, Access::storage_read_write);
                d.edge_vertex = b.read(vx.edge_vertex);
                d.triangles = b.write(b.create_buffer({.size = uint64_t(max_triangles) * 16, .name = "mesh.triangles"}));
                d.neighbours = b.read(vx.neighbours);
                d.surface = b.read(vx.surface);
            },
            [triangles_pipeline, push](const Triangles& d, PassContext& ctx) {
                ctx.dispatch(triangles_pipeline,
                             {d.keys, d.values, d.tsdf_counters, d.blocks, d.voxels, d.table, d.counters, d.edge_vertex,
                              d.triangles, d.neighbours, d.surface},
                             push, {tsdf::k_strided_groups, 1, 1});
            });
        gpu_run::read_into(graph, "mesh.counters.readback", tr.counters, counters);
        gpu_run::read_into(graph, "mesh.positions.readback", vx.positions, positions);
        gpu_run::read_into(graph, "mesh.vertex_keys.readback", vx.vertex_keys, out.edges);
        if (color) gpu_run::read_into(graph, "mesh.colours.readback", vx.vertex_colours, colours);
        gpu_run::read_into(graph, "mesh.triangles.readback", tr.triangles, triangles);
    });
    if (!ok) return ok.error();
    out.counters = counters.at(0);
    if (out.counters.overflow)
        return make_error("marching cubes: more than " + std::to_string(max_vertices) + " vertices or " +
                          std::to_string(max_triangles) + " triangles");
    const uint32_t n = out.counters.vertices;
    out.edges.resize(n);
    out.mesh.positions.reserve(n);
    for (uint32_t i = 0; i < n; ++i) out.mesh.positions.emplace_back(positions[i]);
    if (color)
        for (uint32_t i = 0; i < n; ++i)
            out.mesh.colors.emplace_back(colours[i] & 255u, (colours[i] >> 8) & 255u, (colours[i] >> 16) & 255u);
    for (uint32_t t = 0; t < out.counters.triangles; ++t) {
        const glm::uvec4& tri = triangles[t];
        if (tri.x < n && tri.y < n && tri.z < n) out.mesh.triangles.emplace_back(tri.x, tri.y, tri.z);
    }
    return out;
}

}  // namespace headon::mesh
