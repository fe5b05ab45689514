#include "compute/reenact/body_alignment.h"

#include <optional>

#include "compute/icp/proxy_tracker.h"
#include "engine/util/quoted.h"

namespace headon::reenact {

Result<TorsoAlignment> align_target_torso(gpu::Context& context, const io::RigBundle& rig, const Intrinsics& source_camera,
                                          const Image<uint16_t>& depth_mm, std::span<const glm::dmat4> starts) {
    const io::TriangleMesh& proxy = rig.mesh.proxy;
    io::TriangleMesh torso;
    torso.positions = proxy.positions;
    torso.normals = proxy.normals;
    const auto body = rig.mesh.masks.find("body");
    if (body == rig.mesh.masks.end()) return make_error(quoted(rig.dir / "rig.glb") + " has no body mask");
    for (const glm::uvec3& t : proxy.triangles) {
        bool all = true;
        for (int k = 0; k < 3; ++k) all = all && body->second[t[k]] >= 0.9f;
        if (all) torso.triangles.push_back(t);
    }
    if (torso.triangles.empty()) return make_error(quoted(rig.dir / "rig.glb") + ": no proxy triangle belongs to the body part");
    auto tracker = icp::ProxyTracker::create(context, source_camera, torso, icp::ProxyTrackerParams{});
    if (!tracker) return tracker.error();
    std::optional<TorsoAlignment> best;
    for (const glm::dmat4& start : starts) {
        auto aligned = (*tracker)->align(depth_mm, start);
        if (!aligned) return aligned.error();
        // Aligned once more from there: its agreement is that of the first alignment's result.
        auto again = (*tracker)->align(depth_mm, aligned->camera_from_proxy);
        if (!again) return again.error();
        if (!best || again->agreement > best->agreement)
            best = TorsoAlignment{again->camera_from_proxy, again->agreement, again->inliers};
    }
    if (!best) return make_error("align_target_torso: no start pose");
    return *best;
}

}  // namespace headon::reenact
