#include "apps/headon/face_model_source.h"

#include <unistd.h>

#include <cstdio>

#include "compute/face/face_model_file.h"
#include "compute/face/ict_convert.h"

namespace headon::cli {

Result<face::FaceModel> load_or_convert_face_model(const std::optional<std::string>& path,
                                                   const std::filesystem::path& ict, const char* command) {
    if (path) return face::load_face_model(*path);
    std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("headon-" + std::string(command) + "-" + std::to_string(getpid()));
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) return make_error("cannot create " + dir.string() + ": " + ec.message());
    std::fprintf(stderr, "headon %s: converting %s (pass --face-model FILE to skip this)\n", command, ict.c_str());
    auto report = face::convert_ict({.input = ict, .output = dir / "face_model.glb"});
    Result<face::FaceModel> model = report ? face::load_face_model(dir / "face_model.glb") : Result<face::FaceModel>(report.error());
    std::filesystem::remove_all(dir, ec);
    return model;
}

}  // namespace headon::cli
