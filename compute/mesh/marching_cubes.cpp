#include "compute/mesh/marching_cubes.h"

#include <algorithm>

#include "compute/common/gpu_run.h"
#include "compute/common/pass_helpers.h"
#include "compute/mesh/mc_table.h"
#include "engine/util/pixel_packing.h"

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

MarchingCubesOutput add_marching_cubes(graph::FrameGraph& graph, const tsdf::TsdfVolume& volume,
                                       const tsdf::VolumeHandles& v, uint32_t blocks, const MarchingCubesParams& params) {
    blocks = std::min(blocks, volume.params().max_blocks);
    MarchingCubesOutput out;
    out.color = volume.params().color;
    if (blocks == 0) return out;
    // A surface crossing a block meets about 8² of its 8³ voxels, three edges each at most.
    out.max_vertices = std::max<uint32_t>(blocks * 512u, 1024u);
    out.max_triangles = 2u * out.max_vertices;
    shader::MeshPush push{};
    push.voxel_size = volume.params().voxel_size_m;
    push.min_weight = params.min_weight;
    push.slot_mask = volume.slots() - 1;
    push.invocations = tsdf::k_strided_invocations;
    push.max_vertices = out.max_vertices;
    push.max_triangles = out.max_triangles;
    push.flags = out.color ? 1u : 0u;
    push.max_blocks_hint = volume.params().max_blocks;
    const auto& table = mc_table();
    gpu::ComputePipelineDesc vertices_desc = passes::storage_buffers_pipeline("mesh/mc_vertices", 13, sizeof(push));
    vertices_desc.specialization = {out.color ? 1u : 0u};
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
    const uint32_t max_vertices = out.max_vertices, max_triangles = out.max_triangles;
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
    out.counters = tr.counters;
    out.positions = vx.positions;
    out.colours = vx.vertex_colours;
    out.vertex_keys = vx.vertex_keys;
    out.triangles = tr.triangles;
    return out;
}

void add_marching_cubes_readback(graph::FrameGraph& graph, const MarchingCubesOutput& output,
                                 MarchingCubesReadback& into) {
    into.max_vertices = output.max_vertices;
    into.max_triangles = output.max_triangles;
    into.color = output.color;
    if (output.max_vertices == 0) return;  // no blocks: nothing was added
    gpu_run::read_into(graph, "mesh.counters.readback", output.counters, into.counters);
    gpu_run::read_into(graph, "mesh.positions.readback", output.positions, into.positions);
    gpu_run::read_into(graph, "mesh.vertex_keys.readback", output.vertex_keys, into.vertex_keys);
    if (output.color) gpu_run::read_into(graph, "mesh.colours.readback", output.colours, into.colours);
    gpu_run::read_into(graph, "mesh.triangles.readback", output.triangles, into.triangles);
}

Result<ExtractedMesh> MarchingCubesReadback::to_mesh() const {
    ExtractedMesh out;
    if (max_vertices == 0) return out;
    if (counters.empty()) return make_error("marching cubes: the counters were not read back (graph not executed?)");
    out.counters = counters[0];
    if (out.counters.overflow)
        return make_error("marching cubes: more than " + std::to_string(max_vertices) + " vertices or " +
                          std::to_string(max_triangles) + " triangles");
    const uint32_t n = out.counters.vertices;
    if (n > positions.size() || n > vertex_keys.size() || (color && n > colours.size()) ||
        out.counters.triangles > triangles.size())
        return make_error("marching cubes: the counters exceed the buffers read back");
    out.edges.assign(vertex_keys.begin(), vertex_keys.begin() + n);
    out.mesh.positions.reserve(n);
    for (uint32_t i = 0; i < n; ++i) out.mesh.positions.emplace_back(positions[i]);
    if (color)
        for (uint32_t i = 0; i < n; ++i) out.mesh.colors.push_back(unpack_rgb(colours[i]));
    for (uint32_t t = 0; t < out.counters.triangles; ++t) {
        const glm::uvec4& tri = triangles[t];
        if (tri.x < n && tri.y < n && tri.z < n) out.mesh.triangles.emplace_back(tri.x, tri.y, tri.z);
    }
    return out;
}

Result<ExtractedMesh> extract_mesh(gpu::Context& context, graph::TransientPool& pool, tsdf::TsdfVolume& volume,
                                   uint32_t blocks, const MarchingCubesParams& params) {
    if (std::min(blocks, volume.params().max_blocks) == 0) return ExtractedMesh{};
    MarchingCubesReadback readback;
    auto ok = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
        const tsdf::VolumeHandles handles = volume.import(graph);
        add_marching_cubes_readback(graph, add_marching_cubes(graph, volume, handles, blocks, params), readback);
    });
    if (!ok) return ok.error();
    return readback.to_mesh();
}

}  // namespace headon::mesh
