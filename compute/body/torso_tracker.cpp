#include "compute/body/torso_tracker.h"

#include <algorithm>

#include "compute/depth/depth_passes.h"

namespace headon::body {

Image<uint16_t> clear_above_neck(const Image<uint16_t>& depth_mm, const NeckLine& neck, const TorsoProxyParams& params) {
    Image<uint16_t> out = depth_mm;
    const int cut = neck_cut_row(neck, params, depth_mm.height);
    for (int y = 0; y < cut; ++y)
        for (int x = 0; x < out.width; ++x)
            if (!below_neck(x, y, neck, params)) out.at(x, y) = 0;
    return out;
}

Result<std::unique_ptr<TorsoTracker>> TorsoTracker::create(gpu::Context& context, const Intrinsics& depth,
                                                           const TorsoParams& params) {
    if (auto ok = depth::validate(params.icp.depth, depth); !ok) return ok.error();
    if (params.proxy.calibration_frames < 1) return make_error("torso tracking: at least one calibration frame is needed");
    if (params.proxy.grid_step < 1) return make_error("torso tracking: the proxy's grid step must be at least 1 pixel");
    if (!(params.min_inlier_fraction >= 0 && params.min_inlier_fraction <= 1))
        return make_error("torso tracking: the inlier fraction must lie in [0, 1]");
    return std::unique_ptr<TorsoTracker>(new TorsoTracker(context, depth, params));
}

Result<void> TorsoTracker::add_calibration_frame(const Image<uint16_t>& depth_mm, const NeckLine& neck,
                                                 const Image<glm::u8vec3>* color) {
    if (!building()) return make_error("torso tracking: the proxy is already built");
    if (depth_mm.width != m_intrinsics.width || depth_mm.height != m_intrinsics.height)
        return make_error("torso tracking: a depth frame of " + std::to_string(depth_mm.width) + "×" + std::to_string(depth_mm.height) +
                          ", the camera is " + std::to_string(m_intrinsics.width) + "×" + std::to_string(m_intrinsics.height));
    m_frames.push_back(depth_mm);
    m_necks.push_back(neck);
    if (color && color->width == depth_mm.width && color->height == depth_mm.height)
        m_colors.push_back(*color);
    else
        m_all_colored = false;
    if (int(m_frames.size()) < m_params.proxy.calibration_frames) return {};
    auto proxy = build_torso_proxy(m_frames, m_necks, m_intrinsics, m_params.proxy, m_all_colored ? &m_colors : nullptr);
    m_frames.clear();
    m_necks.clear();
    m_colors.clear();
    if (!proxy) return proxy.error();
    const icp::ProxyTexture texture{proxy->albedo, proxy->uvs};
    auto tracker = icp::ProxyTracker::create(m_context, m_intrinsics, proxy->mesh, m_params.icp,
                                             proxy->uvs.empty() ? nullptr : &texture);
    if (!tracker) return tracker.error();
    m_proxy = std::move(*proxy);
    m_tracker = std::move(*tracker);
    return {};
}

Result<TorsoStep> TorsoTracker::track(const Image<uint16_t>& depth_mm, const NeckLine& neck, const Image<glm::u8vec3>* color) {
    if (building()) return make_error("torso tracking: the proxy is not built yet (calibration frames missing)");
    auto aligned = m_tracker->align(m_params.clear_frames_above_neck ? clear_above_neck(depth_mm, neck, m_params.proxy) : depth_mm,
                                    m_pose, color);
    if (!aligned) return aligned.error();
    TorsoStep step;
    step.inliers = aligned->inliers;
    step.drawn = aligned->drawn;
    step.steps = aligned->steps;
    step.rejected_steps = aligned->rejected_steps;
    step.lost = !(double(aligned->inliers) >= m_params.min_inlier_fraction * double(aligned->drawn)) || aligned->drawn == 0;
    if (!step.lost) m_pose = aligned->camera_from_proxy;
    step.camera_from_rest = m_pose;
    return step;
}

}  // namespace headon::body
