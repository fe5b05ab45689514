#include "compute/reenact/target_face.h"

#include "compute/facetrack/track_eval.h"
#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"

namespace headon::reenact {

Result<TargetFace> TargetFace::create(const face::FaceModel& model, const io::RigBundle& rig) {
    const std::filesystem::path file = rig.dir / "rig.json";
    TargetFace t(model, rig);
    const nlohmann::json* fit = nullptr;
    if (rig.info.contains("stages") && rig.info["stages"].is_object() && rig.info["stages"].contains("face_fit"))
        fit = &rig.info["stages"]["face_fit"];
    if (!fit || !fit->is_object() || !fit->contains("model_to_proxy"))
        return make_error(quoted(file) + " has no stages.face_fit.model_to_proxy: where the target's face is at rest");
    auto face = io::parse_rigid_rows((*fit)["model_to_proxy"], file, "stages.face_fit.model_to_proxy");
    if (!face) return face.error();
    t.m_face = *face;
    const auto identity = fit->find("identity");
    if (identity == fit->end() || !identity->is_array() || identity->size() != model.identity_count)
        return make_error(quoted(file) + ": stages.face_fit.identity is not " + std::to_string(model.identity_count) + " numbers");
    for (const auto& v : *identity) {
        if (!v.is_number()) return make_error(quoted(file) + ": stages.face_fit.identity holds a value that is not a number");
        t.m_identity.push_back(v.get<double>());
    }
    return t;
}

glm::dmat4 TargetFace::model_to_output(const glm::dmat4& face_motion) const { return m_rig->depth_to_colour * face_motion * m_face; }

landmarks::LandmarkPoints TargetFace::landmarks(const glm::dmat4& face_motion, const std::vector<double>& expression) const {
    facetrack::TrackedFace face;
    face.identity = m_identity;
    face.expression = expression.empty() ? std::vector<double>(m_model->expression_count, 0.0) : expression;
    face.model_to_camera = model_to_output(face_motion);
    return facetrack::project_model_landmarks(*m_model, face, m_rig->colour);
}

}  // namespace headon::reenact
