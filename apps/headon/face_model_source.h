#pragma once
// The face model a command works with: `--face-model FILE.glb` if given, else the ICT tarball
// (`--ict`, default ../shared/assets/ict-facekit.tar.xz) converted into a temporary folder that is
// removed afterwards (about 20 s on the 2-core machine). Shared by `conformance` and `synth`.
#include <filesystem>
#include <optional>
#include <string>

#include "compute/face/face_model.h"
#include "engine/util/result.h"

namespace headon::cli {

Result<face::FaceModel> load_or_convert_face_model(const std::optional<std::string>& path,
                                                   const std::filesystem::path& ict, const char* command);

}  // namespace headon::cli
