#include "compute/reenact/target_face.h"

#include "compute/facetrack/track_eval.h"
#include "compute/reenact/rig_face_fit.h"
#include "engine/util/quoted.h"

namespace headon::reenact {

Result<TargetFace> TargetFace::create(const face::FaceModel& model, const io::RigBundle& rig) {
    auto fit = read_rig_face_fit(rig);
    if (!fit) return fit.error();
    if (!fit->identity || fit->identity->size() != model.identity_count)
        return make_error(quoted(rig.dir / "rig.json") + ": stages.face_fit.identity is not " + std::to_string(model.identity_count) +
                          " numbers");
    TargetFace t(model, rig);
    t.m_face = fit->model_to_proxy;
    t.m_identity = std::move(*fit->identity);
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
