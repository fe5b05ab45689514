#pragma once
// A picture of the face fit a person can open: the fitted face (narrow face area, shaded by its
// normal) blended over the frontal frame, the detected landmarks in green and the fitted model's
// landmark vertices projected in red.
#include <vector>

#include <glm/glm.hpp>

#include "compute/face/face_model.h"
#include "compute/landmarks/face_landmarks.h"
#include "engine/util/camera.h"
#include "engine/util/image.h"

namespace headon::facefit {

Image<glm::u8vec3> face_fit_picture(const Image<glm::u8vec3>& frame, const face::FaceModel& model,
                                    const std::vector<glm::dvec3>& posed, const Intrinsics& intrinsics,
                                    const glm::dmat4& camera_from_proxy, const landmarks::LandmarkPoints& detected);

}  // namespace headon::facefit
