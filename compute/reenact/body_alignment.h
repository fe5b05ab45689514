#pragma once
// Self-reenactment's set-up (paper Fig. 12: "we rigidly align the reference target actor body to
// the reference frame of the source actor"): the target's torso placed on the source's depth at the
// source's reference frame. Placing the whole body by the face alone (P_torso = H(s) F⁻¹) assumes the
// source holds its head on its torso as the rig's rest does; a performance that starts with its
// head tilted by 5° then tilts the whole body and moves the shoulders by centimetres (actor 1: the
// torso 5.8° off the truth, the root 2 cm).
//
// The torso's part of the proxy (the body mask ≥ 0.9: the torso below the neck's feathered band) is
// aligned to the source's depth by projective point-to-plane ICP (compute/icp/proxy_tracker.h) from
// each start pose given, and the alignment that agrees best with the depth is kept (the fraction of
// drawn pixels within 5 mm). The reenactor's starts: the rig's frontal keyframe as it is (the same
// actor before the same camera), and carried rigidly so that its head lands on the source's head,
// A = H(s) F⁻¹ P_head(k)⁻¹ (a source elsewhere in the view) — which alone would tilt the torso with
// a head that starts tilted on its neck (actor 1: 3.5° left after the ICP).
#include <span>

#include <glm/glm.hpp>

#include "engine/gpu/context.h"
#include "engine/io/rig_bundle.h"
#include "engine/util/camera.h"
#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::reenact {

struct TorsoAlignment {
    glm::dmat4 torso{1.0};  // the target's torso part: proxy → source (depth) camera
    double agreement = 0;   // of the drawn torso pixels at the start, the fraction within 5 mm of the depth
    float inliers = 0;
};

// Errors: a rig whose torso part has no triangles, the ICP's GPU failures.
Result<TorsoAlignment> align_target_torso(gpu::Context& context, const io::RigBundle& rig, const Intrinsics& source_camera,
                                          const Image<uint16_t>& depth_mm, std::span<const glm::dmat4> starts);

}  // namespace headon::reenact
