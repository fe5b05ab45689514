#pragma once
// The source actor's torso, tracked per frame (paper §6.1.2): first `calibration_frames` frames build
// the torso proxy (compute/body/torso_proxy.h), then each frame aligns it to the frame's depth by
// projective point-to-plane ICP (icp::ProxyTracker: the raster, depth and ICP passes, no new kernel),
// the previous frame's pose being the initial guess. The face tracker calls it once per frame with
// that frame's neck line.
//
// The head and neck move on their own, so they must not pull the torso: the proxy holds no pixel
// above the neck line, and each frame's pixels above its own neck line are cleared before the ICP —
// else the projective association pairs the chin and the neck with the proxy's collar.
#include <memory>
#include <optional>

#include <glm/ext/matrix_double4x4.hpp>

#include "compute/body/torso_proxy.h"
#include "compute/icp/proxy_tracker.h"
#include "engine/gpu/context.h"

namespace headon::body {

struct TorsoParams {
    TorsoProxyParams proxy;
    icp::ProxyTrackerParams icp;
    // A frame is lost when the ICP's last step kept fewer correspondences than this fraction of the
    // proxy drawn at the start pose (a torso that left the view, an occluder): its pose is then the
    // previous one. Tracked frames of seeds 1–5 keep a median 0.37–0.45 (the frame's unsmoothed
    // normals fail the 30° normal test on about half the pixels); a frame without the torso keeps ~0.
    float min_inlier_fraction = 0.15f;
    bool clear_frames_above_neck = true;  // off: the whole frame goes to the ICP (for comparison)
};

struct TorsoStep {
    glm::dmat4 camera_from_rest{1.0};  // the torso's motion since the proxy's frames (rest = identity)
    float inliers = 0;                 // ICP correspondences of the last step
    size_t drawn = 0;                  // proxy pixels drawn at the start pose
    uint32_t steps = 0, rejected_steps = 0;  // the ICP's Gauss–Newton steps taken and skipped
    bool lost = false;
};

class TorsoTracker {
public:
    // Errors: invalid intrinsics or parameters.
    static Result<std::unique_ptr<TorsoTracker>> create(gpu::Context& context, const Intrinsics& depth,
                                                        const TorsoParams& params);

    // True until the proxy has been built from the calibration frames.
    bool building() const { return !m_tracker; }
    // Adds a frame to the proxy's average; the last one builds the proxy. Errors: a frame of another
    // size, a proxy that cannot be built (no body below the neck: the message says why).
    // `color` (registered to depth) on every calibration frame textures the proxy, so that a hybrid
    // method (params.icp.icp.method) adds the photometric term; it is then needed on every tracked
    // frame too (without it that frame is aligned by depth only).
    Result<void> add_calibration_frame(const Image<uint16_t>& depth_mm, const NeckLine& neck,
                                       const Image<glm::u8vec3>* color = nullptr);
    // Errors: called while building, a frame of another size, GPU failures.
    Result<TorsoStep> track(const Image<uint16_t>& depth_mm, const NeckLine& neck, const Image<glm::u8vec3>* color = nullptr);

    const TorsoProxy& proxy() const { return *m_proxy; }  // after building
    // The proxy's depth drawn at a pose (metres, 0 where empty), e.g. for an overlay.
    Result<Image<float>> draw_depth(const glm::dmat4& camera_from_rest) { return m_tracker->draw_depth(camera_from_rest); }

private:
    TorsoTracker(gpu::Context& context, const Intrinsics& depth, const TorsoParams& params)
        : m_context(context), m_intrinsics(depth), m_params(params) {}

    gpu::Context& m_context;
    Intrinsics m_intrinsics;
    TorsoParams m_params;
    std::vector<Image<uint16_t>> m_frames;
    std::vector<NeckLine> m_necks;
    std::vector<Image<glm::u8vec3>> m_colors;
    bool m_all_colored = true;
    std::optional<TorsoProxy> m_proxy;
    std::unique_ptr<icp::ProxyTracker> m_tracker;
    glm::dmat4 m_pose{1.0};
};

// The frame with every pixel above the neck line's cut (below_neck) cleared (0 = invalid).
Image<uint16_t> clear_above_neck(const Image<uint16_t>& depth_mm, const NeckLine& neck, const TorsoProxyParams& params);

}  // namespace headon::body
