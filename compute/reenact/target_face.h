#pragma once
// The target's face model where the renderer draws the target: the rig's fitted identity
// (rig.json stages.face_fit.identity) at a frame's expression, carried by the rendered face's motion
// (MotionTransfer::skinned_face_motion: where the skinned face vertices went, which is not the head
// joint's G_head where part of the face follows the neck) from its rest placement F
// (stages.face_fit.model_to_proxy) into the output (colour) camera. What the mouth insertion needs
// to find the target's lips in the output.
#include <vector>

#include <glm/glm.hpp>

#include "compute/face/face_model.h"
#include "compute/landmarks/face_landmarks.h"
#include "engine/io/rig_bundle.h"
#include "engine/util/result.h"

namespace headon::reenact {

class TargetFace {
public:
    // Errors name rig.json: no face fit, an identity of another length than the model's.
    static Result<TargetFace> create(const face::FaceModel& model, const io::RigBundle& rig);

    // The model → output camera for the face's motion (proxy rest → depth camera).
    glm::dmat4 model_to_output(const glm::dmat4& face_motion) const;
    // The 68 landmark vertices at an expression (empty: neutral), projected into the output.
    landmarks::LandmarkPoints landmarks(const glm::dmat4& face_motion, const std::vector<double>& expression) const;

private:
    TargetFace(const face::FaceModel& model, const io::RigBundle& rig) : m_model(&model), m_rig(&rig) {}
    const face::FaceModel* m_model;
    const io::RigBundle* m_rig;
    glm::dmat4 m_face{1.0};
    std::vector<double> m_identity;
};

}  // namespace headon::reenact
