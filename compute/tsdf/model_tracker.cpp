#include "compute/tsdf/model_tracker.h"

#include <chrono>
#include <cstring>

#include "compute/depth/depth_passes.h"
#include "compute/depth/depth_upload.h"
#include "compute/icp/icp_passes.h"

namespace headon::tsdf {

ModelTracker::ModelTracker(gpu::Context& context, const Intrinsics& intrinsics, const ModelTrackerParams& params,
                           bool with_color, TsdfVolume volume)
    : m_context(context),
      m_intrinsics(intrinsics),
      m_params(params),
      m_with_color(with_color),
      m_pool(context),
      m_volume(std::move(volume)) {}

Result<std::unique_ptr<ModelTracker>> ModelTracker::create(gpu::Context& context, const Intrinsics& intrinsics,
                                                           const ModelTrackerParams& params, bool with_color,
                                                           const glm::dmat4& first_camera_to_world) {
    if (auto ok = depth::validate(params.depth, intrinsics); !ok) return ok.error();
    if (params.depth.levels > int(params.icp.iterations.size()))
        return make_error("frame-to-model: levels must be between 1 and " + std::to_string(params.icp.iterations.size()));
    if (params.icp.method == icp::Method::hybrid)
        return make_error("frame-to-model: only point-to-plane ICP is supported against the model");
    if (params.tsdf.color && !with_color) return make_error("frame-to-model: a colour volume needs colour frames");
    auto volume = TsdfVolume::create(context, params.fusion_params(), "fusion.tsdf");
    if (!volume) return volume.error();
    std::unique_ptr<ModelTracker> tracker(new ModelTracker(context, intrinsics, params, with_color, std::move(*volume)));
    auto state = gpu::Buffer::create(context, {.size = sizeof(shader::IcpState), .name = "fusion.state"});
    if (!state) return state.error();
    tracker->m_state = std::move(*state);
    tracker->m_first_to_world = first_camera_to_world;
    return tracker;
}

Result<icp::OdometryStep> ModelTracker::track(const Image<uint16_t>& depth_mm, const Image<glm::u8vec3>* color) {
    const auto start = std::chrono::steady_clock::now();
    const bool fuse_color = m_params.tsdf.color;

    shader::IcpState state_out = icp::make_state(glm::mat4(1.0f));
    const bool tracking = m_frame > 0;
    graph::FrameGraph graph(&m_context, &m_pool);
    auto uploaded = depth::add_frame_upload(graph, m_intrinsics, depth_mm, color, fuse_color, "frame-to-model", "fusion");
    if (!uploaded) return uploaded.error();
    const depth::DepthInput& input = *uploaded;
    depth::DepthParams frame_params = m_params.depth;
    depth::DepthPyramid frame = depth::add_depth_preprocessing(graph, input, frame_params);
    VolumeHandles volume = m_volume.import(graph);
    const shader::IcpState initial = icp::make_state(glm::mat4(1.0f));
    graph::BufferHandle state =
        graph.add_upload("fusion.state.init", graph.import_buffer("fusion.state", m_state), &initial, sizeof(initial));
    if (tracking) {
        // The model seen from the previous pose, as a pyramid ICP can align to.
        const glm::mat4 camera_from_world(glm::inverse(m_world_from_previous));
        RaycastOutput model = m_volume.add_raycast(graph, volume, camera_from_world, m_intrinsics);
        depth::DepthPyramid target;
        target.levels.push_back({m_intrinsics, model.depth, model.surface, {}, {}});
        for (int level = 1; level < m_params.depth.levels; ++level) {
            const depth::PyramidLevel& fine = target.levels.back();
            const Intrinsics k = m_intrinsics.at_level(level);
            graph::BufferHandle d = depth::add_downsample(graph, fine.depth, fine.intrinsics, level, m_params.depth);
            graph::BufferHandle s = depth::add_vertex_normal(graph, d, k, level, m_params.depth);
            target.levels.push_back({k, d, s, {}, {}});
        }
        state = icp::add_icp_alignment(graph, frame, target, state, m_params.icp);
    }
    ++m_frame;
    m_volume.add_integrate(graph, volume, frame.levels[0].depth, input.color_rgba, state,
                           glm::mat4(m_world_from_previous), m_intrinsics, m_frame);
    graph.add_readback("fusion.state.readback", state, [&](const std::byte* data, size_t) {
        std::memcpy(&state_out, data, sizeof(state_out));
    });
    m_volume.add_counters_readback(graph, volume, m_counters);
    if (auto ok = graph.compile(); !ok) return ok.error();
    if (auto ok = graph.execute(); !ok) return ok.error();
    if (auto ok = m_volume.check_counters(m_counters); !ok) return ok.error();

    icp::OdometryStep step;
    step.profile = graph.profile();
    step.reference_from_frame = glm::dmat4(state_out.target_from_source);
    step.inliers = state_out.inliers;
    step.rejected_steps = state_out.rejected_steps;
    m_world_from_previous = m_world_from_previous * step.reference_from_frame;
    step.camera_to_world = m_first_to_world * m_world_from_previous;
    step.new_keyframe = !tracking;
    step.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return step;
}

}  // namespace headon::tsdf
