#pragma once
// Frame-to-model tracking with TSDF fusion (paper §4.2; KinectFusion's loop on the voxel hash):
// each frame is aligned by projective ICP (compute/icp) against the model ray-cast at the previous
// frame's pose, then fused into the model at the pose found — in one frame graph and one
// submission, since fusion reads ICP's result from its state buffer on the GPU. Poses are relative
// to the first frame (world = the first camera), times first_camera_to_world.
#include <memory>

#include <glm/glm.hpp>

#include "compute/depth/depth_params.h"
#include "compute/icp/icp_params.h"
#include "compute/icp/odometry.h"
#include "compute/tsdf/tsdf_volume.h"
#include "engine/gpu/context.h"

namespace headon::tsdf {

struct ModelTrackerParams {
    depth::DepthParams depth{.bilateral_radius = 0};  // as odometry: smoothing shifts the geometry
    icp::IcpParams icp;
    TsdfParams tsdf;  // its depth range is not used: fusion takes depth's (fusion_params)

    // The volume's parameters: tsdf with the preprocessing's depth range, so that samples the ICP
    // ignores are not fused either. Derived here once instead of by every caller.
    TsdfParams fusion_params() const {
        TsdfParams p = tsdf;
        p.depth_min_m = depth.depth_min_m;
        p.depth_max_m = depth.depth_max_m;
        return p;
    }
};

class ModelTracker {
public:
    static Result<std::unique_ptr<ModelTracker>> create(gpu::Context& context, const Intrinsics& intrinsics,
                                                        const ModelTrackerParams& params, bool with_color,
                                                        const glm::dmat4& first_camera_to_world = glm::dmat4(1.0));

    // The first frame is fused at the origin; later ones are tracked, then fused. An error when the
    // volume overflows (naming its capacity). `color` only when the volume keeps colour.
    Result<icp::OdometryStep> track(const Image<uint16_t>& depth_mm, const Image<glm::u8vec3>* color);

    TsdfVolume& volume() { return m_volume; }
    const shader::TsdfCounters& counters() const { return m_counters; }
    uint32_t frames() const { return m_frame; }

private:
    ModelTracker(gpu::Context& context, const Intrinsics& intrinsics, const ModelTrackerParams& params,
                 bool with_color, TsdfVolume volume);

    gpu::Context& m_context;
    Intrinsics m_intrinsics;
    ModelTrackerParams m_params;
    bool m_with_color;
    graph::TransientPool m_pool;
    TsdfVolume m_volume;
    gpu::Buffer m_state;
    glm::dmat4 m_first_to_world{1.0};
    glm::dmat4 m_world_from_previous{1.0};  // in the first camera's frame
    shader::TsdfCounters m_counters{};
    uint32_t m_frame = 0;
};

}  // namespace headon::tsdf
