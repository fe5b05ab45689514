#pragma once
// The face fit as `headon fit-face --json` writes it (model_to_proxy as rows, identity and expression
// coefficients, the frontal frame), read back for the stages that build on it (`headon transfer`,
// `headon skeleton`). One reader, so every stage refuses a broken fit file with the same words.
#include <filesystem>
#include <optional>

#include "compute/face/face_model.h"
#include "compute/facefit/face_fit.h"

namespace headon::facefit {

struct FaceFitFile {
    FaceFitResult fit;
    std::optional<size_t> frontal_frame;  // absent in a file that does not name it
};

// Errors name the file and the field: not there, not JSON, a missing or non-rigid model_to_proxy,
// coefficient arrays that are missing, not numbers, or of another length than the model's, a
// frontal_frame that is not a non-negative integer.
Result<FaceFitFile> read_face_fit(const std::filesystem::path& path, const face::FaceModel& model);

}  // namespace headon::facefit
