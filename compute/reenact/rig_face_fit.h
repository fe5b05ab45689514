#pragma once
// The face fit a rig bundle records (rig.json stages.face_fit, written by compute/rig/calibration.cpp),
// read once for the reenactment's stages that need where the target's face is: the motion transfer
// (its reference frame) and the target's face model in the output (its identity).
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "engine/io/rig_bundle.h"
#include "engine/util/result.h"

namespace headon::reenact {

struct RigFaceFit {
    glm::dmat4 model_to_proxy{1.0};      // the face model fitted to the proxy at rest
    std::optional<size_t> frontal_frame;  // the body recording's frame the fit used
    std::optional<std::vector<double>> identity;  // the fitted identity coefficients
};

// Errors name rig.json: no stages.face_fit.model_to_proxy, a non-rigid matrix, a frontal_frame that
// is not a non-negative integer, an identity that is not an array of numbers.
Result<RigFaceFit> read_rig_face_fit(const io::RigBundle& rig);

}  // namespace headon::reenact
