#include "compute/facetrack/rig_motion.h"

#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"

namespace headon::facetrack {

Result<RigMotion> RigMotion::create(const io::RigBundle& rig) {
    const std::filesystem::path file = rig.dir / "rig.json";
    const nlohmann::json* fit = nullptr;
    if (rig.info.contains("stages") && rig.info["stages"].is_object() && rig.info["stages"].contains("face_fit"))
        fit = &rig.info["stages"]["face_fit"];
    if (!fit || !fit->is_object() || !fit->contains("model_to_proxy"))
        return make_error(quoted(file) + " has no stages.face_fit.model_to_proxy: where the target's face is at rest");
    auto face = io::parse_rigid_rows((*fit)["model_to_proxy"], file, "stages.face_fit.model_to_proxy");
    if (!face) return face.error();
    RigMotion m;
    m.m_face_inverse = glm::inverse(*face);
    return m;
}

RigMotion::PartMotions RigMotion::next(const glm::dmat4& head_to_camera, const std::optional<glm::dmat4>& torso) {
    PartMotions out;
    out.head = head_to_camera * m_face_inverse;
    // The torso's camera-space motion since s, T(f) T(s)⁻¹, applied to its placement at s.
    if (torso && !m_torso_anchor) m_torso_anchor = glm::inverse(*torso) * out.head;
    out.torso = torso ? *torso * *m_torso_anchor : out.head;
    return out;
}

}  // namespace headon::facetrack
