#pragma once
// The target's face model where the renderer draws the target: the rig's fitted identity
// (rig.json stages.face_fit.identity) at a frame's expression, carried by the rendered head joint
// (G_head of the frame's pose) from its rest placement F (stages.face_fit.model_to_proxy) into the
// output (colour) camera. What the mouth insertion needs to find the target's lips in the output.
#include <vector>

#include <glm/glm.hpp>

#include "compute/body/deform_reference.h"
#include "compute/face/face_model.h"
#include "compute/landmarks/face_landmarks.h"
#include "engine/io/rig_bundle.h"
#include "engine/util/result.h"

namespace headon::reenact {

class TargetFace {
public:
    // Errors name rig.json: no face fit, an identity of another length than the model's.
    static Result<TargetFace> create(const face::FaceModel& model, const io::RigBundle& rig);

    // The model → output camera of a frame's pose.
    glm::dmat4 model_to_output(const body::RigPose& pose) const;
    // The 68 landmark vertices at the pose's expression (empty: neutral), projected into the output.
    landmarks::LandmarkPoints landmarks(const body::RigPose& pose) const;

private:
    TargetFace(const face::FaceModel& model, const io::RigBundle& rig) : m_model(&model), m_rig(&rig) {}
    const face::FaceModel* m_model;
    const io::RigBundle* m_rig;
    glm::dmat4 m_face{1.0};
    std::vector<double> m_identity;
};

}  // namespace headon::reenact
