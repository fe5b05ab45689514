#pragma once
// The face fit as `headon fit-face --json` writes it (model_to_proxy as rows, identity and expression
// coefficients), read back for the stages that build on it (the transfer, the calibration).
#include <filesystem>

#include "compute/face/face_model.h"
#include "compute/facefit/face_fit.h"

namespace headon::transfer {

// Errors name the file and the field: not there, not JSON, a missing or non-rigid model_to_proxy,
// coefficient arrays that are missing, not numbers, or of another length than the model's.
Result<facefit::FaceFitResult> read_face_fit(const std::filesystem::path& path, const face::FaceModel& model);

}  // namespace headon::transfer
