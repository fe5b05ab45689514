#pragma once
// The source's tracked motions as a target rig's part motions (what `headon track --rig` writes;
// issue 12's transfer starts from it). The rig's rest is its body frame 0, which may face anywhere
// (a swivel calibration starts turned away), so motions relative to the source's first frame would
// render the target at that rest. Instead the target's face frame at rest F (rig.json
// stages.face_fit.model_to_proxy: the face model fitted to the proxy) is placed where the source's
// head is:
//   M_head(f)  = H(f) · F⁻¹                          H: the tracked head_to_camera
//   M_torso(f) = T(f) · T(s)⁻¹ · H(s) · F⁻¹          T: the tracked torso motion, s: the first frame
//                                                     with both (the body carried with the head's placement there)
// Before s the torso goes with the head's placement of the frame. body::fit_pose then turns the two
// into joint rotations on the rig's skeleton.
#include <optional>

#include <glm/glm.hpp>

#include "engine/io/rig_bundle.h"
#include "engine/util/result.h"

namespace headon::facetrack {

class RigMotion {
public:
    // Errors name rig.json: no stages.face_fit.model_to_proxy, or not a rigid matrix.
    static Result<RigMotion> create(const io::RigBundle& rig);

    struct PartMotions {
        glm::dmat4 torso{1.0}, head{1.0};
    };
    // `torso`: the tracked torso motion when there is one this frame.
    PartMotions next(const glm::dmat4& head_to_camera, const std::optional<glm::dmat4>& torso);

private:
    glm::dmat4 m_face_inverse{1.0};
    std::optional<glm::dmat4> m_torso_anchor;  // T(s)⁻¹ H(s) F⁻¹
};

}  // namespace headon::facetrack
