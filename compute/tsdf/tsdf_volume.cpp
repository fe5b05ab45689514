#include "compute/tsdf/tsdf_volume.h"

#include <cstring>

#include "compute/common/gpu_run.h"
#include "compute/common/pass_helpers.h"

namespace headon::tsdf {

namespace {

using graph::Access;
using graph::BufferHandle;
using graph::PassBuilder;
using graph::PassContext;
using graph::PassKind;
using passes::storage_buffers_pipeline;

constexpr uint32_t k_voxels = HEADON_TSDF_BLOCK_VOXELS;

uint32_t next_power_of_two(uint64_t v) {
    uint64_t p = 1;
    while (p < v) p <<= 1;
    return uint32_t(p);
}

struct Clear {
    VolumeHandles v;
};
struct One {
    BufferHandle out;
};
struct Allocate {
    BufferHandle counters, keys, values, blocks, stamps, touched, depth, pose;
};
struct Integrate {
    BufferHandle counters, blocks, touched, voxels, colours, depth, rgba, pose;
};
struct Interval {
    BufferHandle counters, blocks, touched, tiles;
};
struct Raycast {
    BufferHandle keys, values, voxels, colours, tiles, depth, surface, colour;
};

glm::uvec3 pixel_groups(const Intrinsics& k) { return {uint32_t((uint64_t(k.width) * k.height + 63) / 64), 1, 1}; }

}  // namespace

Result<TsdfVolume> TsdfVolume::create(gpu::Context& context, const TsdfParams& params, const std::string& name) {
    if (!(params.voxel_size_m >= 0.0005f && params.voxel_size_m <= 0.1f))
        return make_error("tsdf: voxel size " + std::to_string(params.voxel_size_m) + " m is outside 0.0005…0.1 m");
    if (!(params.truncation() >= params.voxel_size_m && params.truncation() <= 32.0f * params.voxel_size_m))
        return make_error("tsdf: truncation " + std::to_string(params.truncation()) +
                          " m must be between 1 and 32 voxels");
    if (!(params.max_weight >= 1.0f)) return make_error("tsdf: the weight cap must be at least 1");
    // The voxel buffer is bound whole: 8 bytes × 512 voxels per block must fit the 2^27-byte storage
    // buffer range every Vulkan device guarantees (lavapipe offers no more).
    if (params.max_blocks < 16 || params.max_blocks > k_max_blocks)
        return make_error("tsdf: max_blocks " + std::to_string(params.max_blocks) + " is outside 16…" +
                          std::to_string(k_max_blocks) + " (one buffer of 8-byte voxels must stay within 128 MiB)");
    if (!(params.depth_min_m > 0.0f && params.depth_max_m > params.depth_min_m))
        return make_error("tsdf: the depth range must satisfy 0 < min < max");
    TsdfVolume volume;
    volume.m_params = params;
    volume.m_slots = next_power_of_two(uint64_t(params.max_blocks) * 2);
    volume.m_name = name;
    const uint64_t voxels = uint64_t(params.max_blocks) * k_voxels;
    struct Want {
        gpu::Buffer* buffer;
        uint64_t bytes;
        const char* what;
    } wants[] = {
        {&volume.m_counters, sizeof(shader::TsdfCounters), "counters"},
        {&volume.m_keys, uint64_t(volume.m_slots) * 4, "keys"},
        {&volume.m_values, uint64_t(volume.m_slots) * 4, "values"},
        {&volume.m_blocks, uint64_t(params.max_blocks) * 16, "blocks"},
        {&volume.m_stamps, uint64_t(params.max_blocks) * 4, "stamps"},
        {&volume.m_touched, uint64_t(params.max_blocks) * 4, "touched"},
        {&volume.m_voxels, voxels * 8, "voxels"},
        {&volume.m_colours, params.color ? voxels * 4 : 16, "colours"},
    };
    for (const Want& w : wants) {
        auto buffer = gpu::Buffer::create(context, {.size = w.bytes, .name = name + "." + w.what});
        if (!buffer)
            return make_error("tsdf: cannot allocate " + std::to_string(w.bytes >> 20) + " MiB for " + w.what + " (" +
                              std::to_string(params.max_blocks) + " blocks): " + buffer.error().reason,
                              buffer.error().vk_result);
        *w.buffer = std::move(*buffer);
    }
    return volume;
}

uint64_t TsdfVolume::block_bytes() const { return uint64_t(k_voxels) * (8 + (m_params.color ? 4 : 0)); }

uint64_t TsdfVolume::capacity_bytes() const {
    return m_counters.size() + m_keys.size() + m_values.size() + m_blocks.size() + m_stamps.size() + m_touched.size() +
           m_voxels.size() + m_colours.size();
}

VolumeHandles TsdfVolume::import(graph::FrameGraph& graph) {
    VolumeHandles v{graph.import_buffer(m_name + ".counters", m_counters),
                    graph.import_buffer(m_name + ".keys", m_keys),
                    graph.import_buffer(m_name + ".values", m_values),
                    graph.import_buffer(m_name + ".blocks", m_blocks),
                    graph.import_buffer(m_name + ".stamps", m_stamps),
                    graph.import_buffer(m_name + ".touched", m_touched),
                    graph.import_buffer(m_name + ".voxels", m_voxels),
                    graph.import_buffer(m_name + ".colours", m_colours)};
    if (m_cleared) return v;
    m_cleared = true;
    return graph
        .add_pass<Clear>(
            "tsdf.clear", PassKind::transfer,
            [&](PassBuilder& b, Clear& d) {
                d.v.counters = b.write(v.counters, Access::transfer_write);
                d.v.keys = b.write(v.keys, Access::transfer_write);
                d.v.values = b.write(v.values, Access::transfer_write);
                d.v.blocks = b.write(v.blocks, Access::transfer_write);
                d.v.stamps = b.write(v.stamps, Access::transfer_write);
                d.v.touched = b.write(v.touched, Access::transfer_write);
                d.v.voxels = b.write(v.voxels, Access::transfer_write);
                d.v.colours = b.write(v.colours, Access::transfer_write);
            },
            [](const Clear& d, PassContext& ctx) {
                ctx.fill_buffer(d.v.counters, 0);
                ctx.fill_buffer(d.v.keys, HEADON_TSDF_EMPTY);
                ctx.fill_buffer(d.v.values, HEADON_TSDF_EMPTY);
                ctx.fill_buffer(d.v.blocks, 0);
                ctx.fill_buffer(d.v.stamps, 0);
                ctx.fill_buffer(d.v.touched, 0);
                ctx.fill_buffer(d.v.voxels, 0);
                ctx.fill_buffer(d.v.colours, 0);
            })
        .v;
}

shader::TsdfPush TsdfVolume::base_push(const Intrinsics& k) const {
    shader::TsdfPush push{};
    push.intrinsics = glm::vec4(float(k.fx), float(k.fy), float(k.cx), float(k.cy));
    push.width = uint32_t(k.width);
    push.height = uint32_t(k.height);
    push.voxel_size = m_params.voxel_size_m;
    push.truncation = m_params.truncation();
    push.max_weight = m_params.max_weight;
    push.depth_min = m_params.depth_min_m;
    push.depth_max = m_params.depth_max_m;
    push.slot_mask = m_slots - 1;
    push.max_blocks = m_params.max_blocks;
    push.invocations = k_strided_invocations;
    push.flags = m_params.color ? 1u : 0u;
    return push;
}

void TsdfVolume::add_integrate(graph::FrameGraph& graph, VolumeHandles& v, BufferHandle depth, BufferHandle rgba,
                               BufferHandle pose, const glm::mat4& world_from_reference, const Intrinsics& k,
                               uint32_t frame) const {
    shader::TsdfPush push = base_push(k);
    push.pose = world_from_reference;
    push.frame = frame;
    const bool color = m_params.color && rgba.valid();
    const gpu::ComputePipeline* begin = graph.compute_pipeline(storage_buffers_pipeline("tsdf/begin", 1, 0));
    const gpu::ComputePipeline* allocate =
        graph.compute_pipeline(storage_buffers_pipeline("tsdf/allocate", 8, sizeof(push)));
    gpu::ComputePipelineDesc integrate_desc = storage_buffers_pipeline("tsdf/integrate", 8, sizeof(push));
    integrate_desc.specialization = {color ? 1u : 0u};
    const gpu::ComputePipeline* integrate = graph.compute_pipeline(integrate_desc);

    v.counters = graph
                     .add_pass<One>(
                         "tsdf.begin", PassKind::compute,
                         [&](PassBuilder& b, One& d) { d.out = b.write(v.counters, Access::storage_read_write); },
                         [begin](const One& d, PassContext& ctx) {
                             ctx.dispatch(begin, {d.out}, nullptr, 0, {1, 1, 1});
                         })
                     .out;
    const auto& a = graph.add_pass<Allocate>(
        "tsdf.allocate", PassKind::compute,
        [&](PassBuilder& b, Allocate& d) {
            d.counters = b.write(v.counters, Access::storage_read_write);
            d.keys = b.write(v.keys, Access::storage_read_write);
            d.values = b.write(v.values, Access::storage_read_write);
            d.blocks = b.write(v.blocks, Access::storage_write);
            d.stamps = b.write(v.stamps, Access::storage_read_write);
            d.touched = b.write(v.touched, Access::storage_write);
            d.depth = b.read(depth);
            d.pose = b.read(pose);
        },
        [allocate, push](const Allocate& d, PassContext& ctx) {
            ctx.dispatch(allocate, {d.counters, d.keys, d.values, d.blocks, d.stamps, d.touched, d.depth, d.pose}, push,
                         {k_strided_groups, 1, 1});
        });
    v.counters = a.counters, v.keys = a.keys, v.values = a.values, v.blocks = a.blocks, v.stamps = a.stamps,
    v.touched = a.touched;
    const auto& in = graph.add_pass<Integrate>(
        "tsdf.integrate", PassKind::compute,
        [&](PassBuilder& b, Integrate& d) {
            d.counters = b.read(v.counters);
            d.blocks = b.read(v.blocks);
            d.touched = b.read(v.touched);
            d.voxels = b.write(v.voxels, Access::storage_read_write);
            d.colours = b.write(v.colours, Access::storage_read_write);
            d.depth = b.read(depth);
            d.rgba = color ? b.read(rgba) : d.depth;
            d.pose = b.read(pose);
        },
        [integrate, push](const Integrate& d, PassContext& ctx) {
            ctx.dispatch(integrate, {d.counters, d.blocks, d.touched, d.voxels, d.colours, d.depth, d.rgba, d.pose}, push,
                         {k_strided_groups, 1, 1});
        });
    v.voxels = in.voxels, v.colours = in.colours;
}

RaycastOutput TsdfVolume::add_raycast(graph::FrameGraph& graph, VolumeHandles& v, const glm::mat4& camera_from_world,
                                      const Intrinsics& k) const {
    shader::TsdfPush push = base_push(k);
    push.pose = camera_from_world;
    const uint64_t pixels = uint64_t(k.width) * uint64_t(k.height);
    const uint64_t tiles = uint64_t((k.width + HEADON_TSDF_TILE - 1) / HEADON_TSDF_TILE) *
                           uint64_t((k.height + HEADON_TSDF_TILE - 1) / HEADON_TSDF_TILE);
    const gpu::ComputePipeline* interval =
        graph.compute_pipeline(storage_buffers_pipeline("tsdf/interval", 4, sizeof(push)));
    gpu::ComputePipelineDesc raycast_desc = storage_buffers_pipeline("tsdf/raycast", 8, sizeof(push));
    raycast_desc.specialization = {m_params.color ? 1u : 0u};
    const gpu::ComputePipeline* raycast = graph.compute_pipeline(raycast_desc);

    BufferHandle tile_buffer =
        graph
            .add_pass<One>(
                "tsdf.interval.clear", PassKind::transfer,
                [&](PassBuilder& b, One& d) {
                    d.out = b.write(b.create_buffer({.size = tiles * 8, .name = "tsdf.tiles"}), Access::transfer_write);
                },
                [](const One& d, PassContext& ctx) { ctx.fill_buffer(d.out, 0); })
            .out;
    tile_buffer = graph
                      .add_pass<Interval>(
                          "tsdf.interval", PassKind::compute,
                          [&](PassBuilder& b, Interval& d) {
                              d.counters = b.read(v.counters);
                              d.blocks = b.read(v.blocks);
                              d.touched = b.read(v.touched);
                              d.tiles = b.write(tile_buffer, Access::storage_read_write);
                          },
                          [interval, push](const Interval& d, PassContext& ctx) {
                              ctx.dispatch(interval, {d.counters, d.blocks, d.touched, d.tiles}, push,
                                           {k_strided_groups, 1, 1});
                          })
                      .tiles;
    const auto& r = graph.add_pass<Raycast>(
        "tsdf.raycast", PassKind::compute,
        [&](PassBuilder& b, Raycast& d) {
            d.keys = b.read(v.keys);
            d.values = b.read(v.values);
            d.voxels = b.read(v.voxels);
            d.colours = b.read(v.colours);
            d.tiles = b.read(tile_buffer);
            d.depth = b.write(b.create_buffer({.size = pixels * 4, .name = "tsdf.raycast.depth"}));
            d.surface = b.write(b.create_buffer({.size = pixels * 16, .name = "tsdf.raycast.surface"}));
            d.colour = b.write(b.create_buffer({.size = pixels * 4, .name = "tsdf.raycast.colour"}));
        },
        [raycast, push, k](const Raycast& d, PassContext& ctx) {
            ctx.dispatch(raycast, {d.keys, d.values, d.voxels, d.colours, d.tiles, d.depth, d.surface, d.colour}, push,
                         pixel_groups(k));
        });
    return {r.depth, r.surface, r.colour};
}

void TsdfVolume::add_counters_readback(graph::FrameGraph& graph, const VolumeHandles& v,
                                       shader::TsdfCounters& out) const {
    graph.add_readback(m_name + ".counters.readback", v.counters, [&out](const std::byte* data, size_t size) {
        std::memcpy(&out, data, std::min(size, sizeof(out)));
    });
}

Result<void> TsdfVolume::check_counters(const shader::TsdfCounters& c) const {
    if (c.overflow & HEADON_TSDF_OVERFLOW_BLOCKS)
        return make_error("tsdf: the volume is full: all " + std::to_string(m_params.max_blocks) +
                          " blocks are allocated (raise the block capacity, use larger voxels or cut the depth range)");
    if (c.overflow & HEADON_TSDF_OVERFLOW_PROBES)
        return make_error("tsdf: the hash table (" + std::to_string(m_slots) + " slots for " +
                          std::to_string(m_params.max_blocks) + " blocks) could not place a block within " +
                          std::to_string(HEADON_TSDF_MAX_PROBES) + " probes");
    return {};
}

Result<VolumeSnapshot> TsdfVolume::download(gpu::Context& context, graph::TransientPool& pool) {
    VolumeSnapshot s;
    std::vector<shader::TsdfCounters> counters;
    auto ok = gpu_run::run_once(context, pool, [&](graph::FrameGraph& graph) {
        VolumeHandles v = import(graph);
        gpu_run::read_into(graph, m_name + ".counters.download", v.counters, counters);
        gpu_run::read_into(graph, m_name + ".keys.download", v.keys, s.keys);
        gpu_run::read_into(graph, m_name + ".values.download", v.values, s.values);
        gpu_run::read_into(graph, m_name + ".blocks.download", v.blocks, s.blocks);
        gpu_run::read_into(graph, m_name + ".touched.download", v.touched, s.touched);
        gpu_run::read_into(graph, m_name + ".voxels.download", v.voxels, s.voxels);
        if (m_params.color) gpu_run::read_into(graph, m_name + ".colours.download", v.colours, s.colours);
    });
    if (!ok) return ok.error();
    if (!counters.empty()) s.counters = counters[0];
    return s;
}

}  // namespace headon::tsdf
