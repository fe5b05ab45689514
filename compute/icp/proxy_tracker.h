#pragma once
// The rigid pose of a proxy mesh in a depth frame by projective point-to-plane ICP: the head of an
// eye-calibration frame against the fused proxy (paper §4.1: "for the eye calibration sequence, we
// also estimate the rigid pose for each frame, by fitting the previously obtained model using a
// projective point-to-plane ICP"), the rig's head and torso parts, and the source actor's torso
// (paper §6.1.2, compute/body/torso_tracker.h). Shared here because all of them are "draw a mesh
// at a start pose, align the frame's depth to it".
// One frame graph per call: the proxy drawn by the raster pass (compute/raster) at the starting
// pose, its depth turned into a pyramid (compute/depth), the frame's depth pyramid, and the
// coarse-to-fine alignment of compute/icp; one readback of the ICP state and the drawn depth.
// No new kernel: the passes are the existing raster, depth and ICP ones.
#include <memory>
#include <optional>

#include <glm/ext/matrix_double4x4.hpp>

#include "compute/depth/depth_params.h"
#include "compute/icp/icp_params.h"
#include "compute/raster/static_mesh.h"
#include "compute/raster/texture.h"
#include "engine/gpu/context.h"
#include "engine/gpu/resources.h"
#include "engine/graph/transient_pool.h"
#include "engine/io/mesh_file.h"
#include "engine/util/camera.h"
#include "engine/util/image.h"

namespace headon::icp {

struct ProxyTrackerParams {
    depth::DepthParams depth{.bilateral_radius = 0};  // as odometry: smoothing shifts the geometry
    IcpParams icp;
    // A drawn proxy pixel "agrees" with the frame within this depth difference: ~4σ of the sensor's
    // depth noise at 0.8 m (1.2 mm), well under the few millimetres two people's shapes differ by
    // (at 1 cm another actor's proxy still agreed on up to 87 % of its pixels).
    float agreement_m = 0.005f;
};

struct ProxyAlignment {
    glm::dmat4 camera_from_proxy{1.0};  // after the alignment
    float inliers = 0;                  // ICP correspondences of the last step
    uint32_t steps = 0, rejected_steps = 0;  // Gauss–Newton steps taken and skipped (singular, too few inliers)
    // The proxy drawn at the *starting* pose against the frame's depth: of the drawn pixels where
    // the frame has depth, the fraction within agreement_m, and the median |difference|.
    double agreement = 0, median_difference_mm = 0;
    size_t compared = 0, drawn = 0;
};

// Optional colour for the photometric term of the hybrid ICP (params.icp.method = hybrid): the
// proxy drawn with this albedo (unlit: the SH lighting is a constant 1) gives the target's
// intensity, the frame's registered colour the source's.
struct ProxyTexture {
    Image<glm::u8vec4> albedo;
    std::vector<glm::vec2> uvs;  // one per proxy vertex, glTF convention (origin top left)
};

class ProxyTracker {
public:
    // Errors: invalid intrinsics or parameters, an empty proxy, GPU allocation.
    // With `texture` (uvs of another count: an error) and a hybrid method, align() uses colour too.
    static Result<std::unique_ptr<ProxyTracker>> create(gpu::Context& context, const Intrinsics& intrinsics,
                                                        const io::TriangleMesh& proxy, const ProxyTrackerParams& params,
                                                        const ProxyTexture* texture = nullptr);

    // Aligns the proxy, starting at `start` (proxy → camera), to the frame's depth — and to its colour
    // (registered to depth) when the tracker has a texture and a hybrid method; else point-to-plane.
    Result<ProxyAlignment> align(const Image<uint16_t>& depth_mm, const glm::dmat4& start,
                                 const Image<glm::u8vec3>* color = nullptr);

    // The proxy's depth drawn at `camera_from_proxy` (metres, 0 where empty), e.g. to lift points.
    Result<Image<float>> draw_depth(const glm::dmat4& camera_from_proxy);

private:
    ProxyTracker(gpu::Context& context, const Intrinsics& intrinsics, const ProxyTrackerParams& params);

    gpu::Context& m_context;
    Intrinsics m_intrinsics;
    ProxyTrackerParams m_params;
    graph::TransientPool m_pool;
    std::optional<raster::StaticMesh> m_proxy;
    std::optional<raster::Texture> m_texture;
    std::vector<glm::vec2> m_uvs;
    gpu::Buffer m_state;
};

}  // namespace headon::icp
