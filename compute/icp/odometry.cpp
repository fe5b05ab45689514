#include "compute/icp/odometry.h"

#include <chrono>
#include <cmath>
#include <cstring>

#include "compute/depth/depth_upload.h"
#include "compute/icp/icp_passes.h"
#include "engine/util/rotation.h"

namespace headon::icp {

namespace {

struct StateUpload {
    graph::BufferHandle state;
};

}  // namespace

RgbdOdometry::RgbdOdometry(gpu::Context& context, const Intrinsics& intrinsics, const OdometryParams& params,
                           bool with_color)
    : m_context(context), m_intrinsics(intrinsics), m_params(params), m_with_color(with_color), m_pool(context) {}

Result<std::unique_ptr<RgbdOdometry>> RgbdOdometry::create(gpu::Context& context, const Intrinsics& intrinsics,
                                                           const OdometryParams& params, bool with_color,
                                                           const glm::dmat4& first_camera_to_world) {
    if (intrinsics.width <= 0 || intrinsics.height <= 0 || intrinsics.fx <= 0 || intrinsics.fy <= 0)
        return make_error("odometry: invalid intrinsics");
    if (auto ok = depth::validate(params.depth, intrinsics); !ok) return ok.error();
    if (params.depth.levels > int(params.icp.iterations.size()))
        return make_error("odometry: levels must be between 1 and " + std::to_string(params.icp.iterations.size()));
    if (params.icp.method == Method::hybrid && !with_color)
        return make_error("odometry: the hybrid method needs colour frames");
    std::unique_ptr<RgbdOdometry> odometry(new RgbdOdometry(context, intrinsics, params, with_color));
    for (int s = 0; s < 2; ++s) {
        auto slot = depth::PyramidStorage::create(context, intrinsics, params.depth.levels, with_color,
                                                  "odometry.slot" + std::to_string(s));
        if (!slot) return slot.error();
        odometry->m_slots[s] = std::move(*slot);
    }
    auto state = gpu::Buffer::create(context, {.size = sizeof(shader::IcpState), .name = "odometry.state"});
    if (!state) return state.error();
    odometry->m_state = std::move(*state);
    odometry->m_reference_to_world = first_camera_to_world;
    return odometry;
}

Result<OdometryStep> RgbdOdometry::track(const Image<uint16_t>& depth_mm, const Image<glm::u8vec3>* color) {
    auto start = std::chrono::steady_clock::now();

    const int frame_slot = m_has_reference ? 1 - m_reference_slot : m_reference_slot;
    const glm::dmat4 guess = m_params.mode == ReferenceMode::keyframe ? m_last_reference_from_frame : glm::dmat4(1.0);
    shader::IcpState state_out{};

    graph::FrameGraph graph(&m_context, &m_pool);
    auto uploaded = depth::add_frame_upload(graph, m_intrinsics, depth_mm, color, m_with_color, "odometry", "odometry");
    if (!uploaded) return uploaded.error();
    const depth::DepthInput& input = *uploaded;
    depth::DepthPyramid frame_storage = m_slots[frame_slot].import(graph);
    depth::DepthPyramid frame = depth::add_depth_preprocessing(graph, input, m_params.depth, &frame_storage);
    if (m_has_reference) {
        depth::DepthPyramid reference = m_slots[m_reference_slot].import(graph);
        shader::IcpState initial = make_state(glm::mat4(guess));
        graph::BufferHandle state = graph.add_upload("odometry.state.init", graph.import_buffer("odometry.state", m_state),
                                                     &initial, sizeof(initial));
        state = add_icp_alignment(graph, frame, reference, state, m_params.icp);
        graph.add_readback("odometry.state.readback", state, [&](const std::byte* data, size_t) {
            std::memcpy(&state_out, data, sizeof(state_out));
        });
    }
    if (auto ok = graph.compile(); !ok) return ok.error();
    if (auto ok = graph.execute(); !ok) return ok.error();

    OdometryStep step;
    step.profile = graph.profile();
    if (!m_has_reference) {
        m_has_reference = true;
        step.camera_to_world = m_reference_to_world;
        step.new_keyframe = true;
    } else {
        step.reference_from_frame = glm::dmat4(state_out.target_from_source);
        step.inliers = state_out.inliers;
        step.rejected_steps = state_out.rejected_steps;
        step.camera_to_world = m_reference_to_world * step.reference_from_frame;
        bool switch_reference = m_params.mode == ReferenceMode::frame_to_frame;
        if (!switch_reference) {
            // The first frame aligned to a keyframe sets the overlap the later ones are held to.
            if (m_reference_inliers <= 0) m_reference_inliers = state_out.inliers;
            switch_reference = state_out.inliers < m_params.keyframe_min_overlap * m_reference_inliers ||
                               glm::length(glm::dvec3(step.reference_from_frame[3])) > m_params.keyframe_max_translation_m ||
                               rotation_angle_deg(step.reference_from_frame) > m_params.keyframe_max_rotation_deg;
        }
        if (switch_reference) {
            m_reference_slot = frame_slot;
            m_reference_to_world = step.camera_to_world;
            m_last_reference_from_frame = glm::dmat4(1.0);
            m_reference_inliers = 0;
            step.new_keyframe = true;
        } else {
            m_last_reference_from_frame = step.reference_from_frame;
        }
    }
    step.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return step;
}

}  // namespace headon::icp
