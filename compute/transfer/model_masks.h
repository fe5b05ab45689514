#pragma once
// The region masks of issue 9 item 4 defined on the face model, per render vertex, before they are
// carried onto the proxy: the left and right eye and the mouth interior. The ICT model has no such
// masks of its own, so they come from its landmarks: the outline of each eye (iBUG 36–41, 42–47)
// and of the inner lips (60–67), in the model's frontal view (x, y: the face looks toward −z), at the
// fitted identity with a neutral expression, on the face and eyeball regions only. Inside an outline and up to a margin outside it a vertex
// has mask 1, falling linearly to 0 over a second margin (cv::pointPolygonTest's signed distance). Left and right are the
// actor's own, as in ICT's region and target names (eyeBlink_L, eyeball_left): the outline nearer
// ICT's left eyeball is the left eye.
#include <vector>

#include <glm/glm.hpp>

#include "compute/face/face_model.h"
#include "compute/transfer/transfer_params.h"
#include "engine/util/result.h"

namespace headon::transfer {

// Components of a render vertex's mask vector.
enum MaskChannel : int { eye_left = 0, eye_right = 1, mouth_interior = 2 };

// Per render vertex (x: eye_left, y: eye_right, z: mouth_interior, w: 0); `neutral` are the model's
// render vertices at the fitted identity (model space). Errors: no landmarks, no eyeball regions.
Result<std::vector<glm::vec4>> model_region_masks(const face::FaceModel& model, const std::vector<glm::dvec3>& neutral,
                                                  const TransferParams& params);

}  // namespace headon::transfer
