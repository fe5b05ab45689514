#pragma once
// The face fit against the synthetic studio's ground truth (issue 9 item 10): the actor's true face
// is the model at the actor's identity (groundtruth/actor.json) and the proxy frame's expression,
// posed by that frame's head pose. The proxy lives in the camera of the first fused frame, so that
// frame's head_to_camera is the true model → proxy transform.
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "compute/face/face_model.h"
#include "compute/facefit/face_fit.h"
#include "compute/landmarks/face_landmarks.h"
#include "engine/io/sequence.h"
#include "engine/util/camera.h"

namespace headon::facefit {

struct FaceFitTruth {
    std::vector<double> identity, expression;
    glm::dmat4 model_to_proxy{1.0};
    landmarks::LandmarkPoints frontal_landmarks{};  // landmarks_2d of the frontal frame
};

// Errors name the file and field: no actor.json, no identity, no head_pose or landmarks_2d.
Result<FaceFitTruth> load_face_fit_truth(const io::Sequence& sequence, size_t proxy_frame, size_t frontal_frame);

// The error over one part of the narrow face area, split along the true surface: `normal_mm` is the
// mean signed distance along the true normal (+ outside), `tangential_mm` the mean length of the rest
// (the face slid along its own surface, which a fit to the proxy alone cannot see).
struct FaceRegionError {
    std::string name;
    size_t vertices = 0;
    double mean_mm = 0, normal_mm = 0, tangential_mm = 0;
};

// The narrow face area in parts, each vertex by its nearest of the inner landmarks 17–67 on the mean
// face (brows, eyes, nose, mouth), "forehead" more than 1 cm above the brows, "jaw" where the nearest
// landmark is on the contour 0–16; "all" last.
std::vector<std::pair<std::string, std::vector<uint32_t>>> face_error_regions(const face::FaceModel& model);

struct FaceFitErrors {
    double face_mean_mm = 0, face_p95_mm = 0, face_max_mm = 0;  // ICT's narrow face area, vertex to vertex
    double full_face_mean_mm = 0;                               // ICT's full face area
    double shape_mean_mm = 0;  // narrow face area after the best rigid alignment to the truth: shape alone
    double landmark_reproj_px = 0;        // all 68 fitted landmark vertices projected into the frontal frame
    double landmark_reproj_inner_px = 0;  // 17–67
    double initial_face_mean_mm = 0;      // the rigid start with the mean face, for comparison
    std::vector<FaceRegionError> regions;  // face_error_regions, the fitted face against the truth
};

FaceFitErrors evaluate_face_fit(const face::FaceModel& model, const FaceFitResult& fit, const FaceFitTruth& truth,
                                const Intrinsics& intrinsics, const glm::dmat4& camera_from_proxy);

// Projections of the fitted model's 68 landmark vertices into a camera (engine pixel convention).
landmarks::LandmarkPoints project_landmarks(const face::FaceModel& model, const std::vector<glm::dvec3>& posed,
                                            const Intrinsics& intrinsics, const glm::dmat4& camera_from_proxy);

}  // namespace headon::facefit
