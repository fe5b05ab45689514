#include "compute/facefit/fit_file.h"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"

namespace headon::facefit {

namespace {

Result<std::vector<double>> coefficients(const nlohmann::json& json, const std::filesystem::path& path,
                                         const char* field, uint32_t expected) {
    const std::string where = "face fit " + quoted(path) + ": '" + field + "'";
    if (!json.contains(field) || !json[field].is_array()) return make_error(where + " is missing or not an array");
    const nlohmann::json& a = json[field];
    if (a.size() != expected)
        return make_error(where + " has " + std::to_string(a.size()) + " values, the face model " + std::to_string(expected));
    std::vector<double> out;
    for (const nlohmann::json& v : a) {
        if (!v.is_number() || !std::isfinite(v.get<double>())) return make_error(where + " holds a value that is not a finite number");
        out.push_back(v.get<double>());
    }
    return out;
}

}  // namespace

Result<FaceFitFile> read_face_fit(const std::filesystem::path& path, const face::FaceModel& model) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return make_error("face fit " + quoted(path) + " does not exist");
    std::ifstream in(path);
    if (!in) return make_error("face fit: cannot read " + quoted(path));
    const nlohmann::json json = nlohmann::json::parse(in, nullptr, false);
    if (json.is_discarded() || !json.is_object())
        return make_error("face fit " + quoted(path) + " is not a JSON object (truncated?)");
    if (!json.contains("model_to_proxy")) return make_error("face fit " + quoted(path) + " has no 'model_to_proxy'");
    auto pose = io::parse_rigid_rows(json["model_to_proxy"], path, "model_to_proxy");
    if (!pose) return pose.error();
    auto identity = coefficients(json, path, "identity", model.identity_count);
    if (!identity) return identity.error();
    auto expression = coefficients(json, path, "expression", model.expression_count);
    if (!expression) return expression.error();
    FaceFitFile file;
    FaceFitResult& fit = file.fit;
    fit.model_to_proxy = fit.initial_model_to_proxy = *pose;
    fit.identity = std::move(*identity);
    fit.expression = std::move(*expression);
    if (json.contains("frontal_frame")) {
        if (!json["frontal_frame"].is_number_unsigned())
            return make_error("face fit " + quoted(path) + ": 'frontal_frame' is not a frame index");
        file.frontal_frame = json["frontal_frame"].get<size_t>();
    }
    return file;
}

}  // namespace headon::facefit
