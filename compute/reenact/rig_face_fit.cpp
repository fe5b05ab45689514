#include "compute/reenact/rig_face_fit.h"

#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"

namespace headon::reenact {

Result<RigFaceFit> read_rig_face_fit(const io::RigBundle& rig) {
    const std::filesystem::path file = rig.dir / "rig.json";
    const nlohmann::json* fit = nullptr;
    if (rig.info.contains("stages") && rig.info["stages"].is_object() && rig.info["stages"].contains("face_fit"))
        fit = &rig.info["stages"]["face_fit"];
    if (!fit || !fit->is_object() || !fit->contains("model_to_proxy"))
        return make_error(quoted(file) + " has no stages.face_fit.model_to_proxy: where the target's face is at rest");
    auto face = io::parse_rigid_rows((*fit)["model_to_proxy"], file, "stages.face_fit.model_to_proxy");
    if (!face) return face.error();
    RigFaceFit out;
    out.model_to_proxy = *face;
    if (const auto frontal = fit->find("frontal_frame"); frontal != fit->end()) {
        if (!frontal->is_number_integer() || frontal->get<int64_t>() < 0)
            return make_error(quoted(file) + ": stages.face_fit.frontal_frame is not a non-negative integer");
        out.frontal_frame = frontal->get<size_t>();
    }
    if (const auto identity = fit->find("identity"); identity != fit->end()) {
        if (!identity->is_array()) return make_error(quoted(file) + ": stages.face_fit.identity is not an array");
        out.identity.emplace();
        for (const auto& v : *identity) {
            if (!v.is_number()) return make_error(quoted(file) + ": stages.face_fit.identity holds a value that is not a number");
            out.identity->push_back(v.get<double>());
        }
    }
    return out;
}

}  // namespace headon::reenact
