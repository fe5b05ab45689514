#pragma once
// Frame-by-frame RGB-D odometry on the GPU: one frame graph per frame (upload, depth
// preprocessing into a persistent pyramid, coarse-to-fine alignment against the reference frame,
// one readback of the 80-byte state). Frame-to-frame aligns to the previous frame; keyframe mode
// keeps aligning to one keyframe until the overlap or the motion says to take a new one.
// Frame-to-model tracking (against the fused TSDF) is tsdf::ModelTracker, compute/tsdf/model_tracker.h.
#include <memory>
#include <string>

#include <glm/glm.hpp>

#include "compute/depth/depth_params.h"
#include "compute/depth/depth_passes.h"
#include "compute/icp/icp_params.h"
#include "engine/gpu/context.h"
#include "engine/graph/frame_graph.h"
#include "engine/util/camera.h"
#include "engine/util/image.h"

namespace headon::icp {

enum class ReferenceMode { frame_to_frame, keyframe };

struct OdometryParams {
    // No bilateral smoothing for odometry: on 7-Scenes redkitchen 0–99 (the real sequence with
    // ground truth we have) radius 0 beats radius 2 for both methods — hybrid ATE 0.84 vs 1.22 cm,
    // point-to-plane 2.06 vs 2.39 cm (docs/accuracy.md) — smoothing shifts the geometry that the
    // photometric and point-to-plane terms align. Other stages keep DepthParams' default.
    depth::DepthParams depth{.bilateral_radius = 0};
    IcpParams icp;
    ReferenceMode mode = ReferenceMode::frame_to_frame;
    // Keyframe mode: a new keyframe when the inliers fall below this fraction of those of the first
    // frame aligned to the keyframe, or the motion since the keyframe exceeds these bounds.
    float keyframe_min_overlap = 0.6f;
    float keyframe_max_translation_m = 0.15f;
    float keyframe_max_rotation_deg = 10.0f;
};

struct OdometryStep {
    glm::dmat4 camera_to_world{1.0};  // of the new frame, in the first frame's world
    glm::dmat4 reference_from_frame{1.0};
    float inliers = 0;
    uint32_t rejected_steps = 0;
    bool new_keyframe = false;
    graph::Profile profile;  // per-pass GPU times of this frame
    double wall_ms = 0;      // build + compile + execute + readback, as the CPU saw it
};

class RgbdOdometry {
public:
    static Result<std::unique_ptr<RgbdOdometry>> create(gpu::Context& context, const Intrinsics& intrinsics,
                                                        const OdometryParams& params, bool with_color,
                                                        const glm::dmat4& first_camera_to_world = glm::dmat4(1.0));

    // The first call only builds the reference pyramid (its pose is first_camera_to_world).
    Result<OdometryStep> track(const Image<uint16_t>& depth_mm, const Image<glm::u8vec3>* color);

private:
    RgbdOdometry(gpu::Context& context, const Intrinsics& intrinsics, const OdometryParams& params, bool with_color);

    gpu::Context& m_context;
    Intrinsics m_intrinsics;
    OdometryParams m_params;
    bool m_with_color;
    graph::TransientPool m_pool;
    depth::PyramidStorage m_slots[2];
    gpu::Buffer m_state;
    int m_reference_slot = 0;  // slot holding the keyframe (or previous frame)
    bool m_has_reference = false;
    glm::dmat4 m_reference_to_world{1.0};
    glm::dmat4 m_last_reference_from_frame{1.0};  // initial guess for the next frame (keyframe mode)
    float m_reference_inliers = 0;                 // inliers of the first frame aligned to the keyframe
};

}  // namespace headon::icp
