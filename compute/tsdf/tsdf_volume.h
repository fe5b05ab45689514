#pragma once
// The voxel-hashed TSDF on the GPU (common/tsdf_interface.h has the layout): persistent buffers
// imported into each frame's graph, and the passes that fuse a depth frame into it and ray-cast it.
//
// Per frame, add_integrate adds tsdf.begin (clears the touched count), tsdf.allocate (blocks in the
// truncation bands of the depth pixels) and tsdf.integrate (running averages over the touched
// blocks); add_raycast adds tsdf.interval (per-tile depth ranges of the blocks the last integration
// touched) and tsdf.raycast (depth, surface record and colour per pixel). The frame's pose comes
// from a GPU buffer whose first 64 bytes are a mat4 reference_from_frame (an IcpState), times a
// host matrix world_from_reference, so frame-to-model tracking feeds its ICP result straight into
// fusion within one submission.
//
// Memory is bounded: max_blocks blocks and a table of slots, allocated once. When the capacity or
// the table is exhausted the counters' overflow bits say so and check_counters() returns an error
// naming the capacity; the volume's contents are then incomplete.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "common/tsdf_interface.h"
#include "compute/tsdf/tsdf_params.h"
#include "engine/gpu/resources.h"
#include "engine/graph/frame_graph.h"
#include "engine/util/camera.h"

namespace headon::tsdf {

// The volume's buffers as handles of one graph (each pass returns their next versions here).
struct VolumeHandles {
    graph::BufferHandle counters, keys, values, blocks, stamps, touched, voxels, colours;
};

struct RaycastOutput {
    graph::BufferHandle depth;    // float camera z, 0 = no surface
    graph::BufferHandle surface;  // vec4 (z, normal.xyz) as depth::PyramidLevel::surface, 0 = none
    graph::BufferHandle colour;   // RGBA8 per pixel (0 without colour)
};

// Host copy of the whole volume (tests, conformance, CPU references).
struct VolumeSnapshot {
    shader::TsdfCounters counters{};
    std::vector<uint32_t> keys, values;
    std::vector<glm::ivec4> blocks;  // counters.blocks entries are meaningful
    std::vector<uint32_t> touched;   // counters.touched entries: blocks the last allocation touched
    std::vector<glm::vec2> voxels;   // (tsdf, weight) per voxel, block-major
    std::vector<uint32_t> colours;   // RGBA8, empty without colour
};

class TsdfVolume {
public:
    static Result<TsdfVolume> create(gpu::Context& context, const TsdfParams& params, const std::string& name = "tsdf");

    const TsdfParams& params() const { return m_params; }
    uint32_t slots() const { return m_slots; }
    // Bytes of GPU memory the volume holds (all buffers at capacity).
    uint64_t capacity_bytes() const;
    // Bytes per allocated block (voxels and colours) and of the hash table.
    uint64_t block_bytes() const;
    uint64_t table_bytes() const { return uint64_t(m_slots) * 8; }

    // The persistent buffers, cleared on the first import (a fill pass).
    VolumeHandles import(graph::FrameGraph& graph);

    // Fuses `depth` (float metres, width·height of k) and optionally `rgba` (RGBA8, registered to
    // depth) seen from world_from_reference · (mat4 at the start of `pose`). `frame` ≥ 1, new per call.
    void add_integrate(graph::FrameGraph& graph, VolumeHandles& volume, graph::BufferHandle depth,
                       graph::BufferHandle rgba, graph::BufferHandle pose, const glm::mat4& world_from_reference,
                       const Intrinsics& k, uint32_t frame) const;

    // Ray-casts the model at camera_from_world, within the intervals of the blocks the last
    // add_integrate touched (the surface a tracker saw last).
    RaycastOutput add_raycast(graph::FrameGraph& graph, VolumeHandles& volume, const glm::mat4& camera_from_world,
                              const Intrinsics& k) const;

    // Reads the 16-byte counters back into `out` after the graph executes.
    void add_counters_readback(graph::FrameGraph& graph, const VolumeHandles& volume, shader::TsdfCounters& out) const;
    // An error naming the capacity if an overflow bit is set.
    Result<void> check_counters(const shader::TsdfCounters& counters) const;

    // Runs a graph that copies the whole volume to the host.
    Result<VolumeSnapshot> download(gpu::Context& context, graph::TransientPool& pool);

private:
    shader::TsdfPush base_push(const Intrinsics& k) const;

    TsdfParams m_params;
    uint32_t m_slots = 0;
    std::string m_name;
    gpu::Buffer m_counters, m_keys, m_values, m_blocks, m_stamps, m_touched, m_voxels, m_colours;
    bool m_cleared = false;
};

// The most blocks a volume can hold: its voxel buffer (4 KiB per block) within the 128 MiB storage
// buffer range Vulkan guarantees.
constexpr uint32_t k_max_blocks = 32768;

// Invocations of the strided TSDF dispatches (allocate, integrate, interval; marching cubes): enough
// to fill lavapipe's threads several times over; a real GPU would want more.
constexpr uint32_t k_strided_groups = 64;
constexpr uint32_t k_strided_invocations = k_strided_groups * 64;

}  // namespace headon::tsdf
