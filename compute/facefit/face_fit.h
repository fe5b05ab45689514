#pragma once
// The face-model fit of issue 9 item 3, end to end on one device: the fit problem built from a proxy
// mesh and lifted landmarks, a rigid start from the landmarks, every LM stage in one submission
// (facefit_passes.h), the result read back once.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "compute/face/blendshape_passes.h"
#include "compute/facefit/facefit_params.h"
#include "engine/gpu/context.h"
#include "engine/io/mesh_file.h"

namespace headon::facefit {

struct FaceFitInput {
    const io::TriangleMesh* proxy = nullptr;  // proxy space, with vertex normals
    std::vector<glm::dvec3> landmarks;        // 68 (iBUG order), proxy space
    std::vector<double> landmark_weights;     // 68, relative; 0 = not used (not lifted, jaw contour)
    // A start other than the landmarks' rigid alignment of the mean face (e.g. a previous fit).
    std::optional<glm::dmat4> initial_pose;
    std::vector<double> initial_identity, initial_expression;
};

struct FaceFitResult {
    glm::dmat4 model_to_proxy{1.0};
    glm::dmat4 initial_model_to_proxy{1.0};  // the rigid start from the landmarks
    std::vector<double> identity, expression;
    double energy = 0;
    uint32_t accepted_steps = 0, rejected_steps = 0, failed_solves = 0, iterations = 0;
    uint32_t dense_constraints = 0, dense_kept = 0;  // of the final evaluation
    double landmark_rms_mm = 0;  // fitted landmark vertices against their lifted targets (weight > 0)
    double gpu_ms = 0;
    std::vector<std::pair<std::string, double>> pass_ms;  // GPU time per kind of pass, summed over iterations
};

// Errors: no proxy normals, fewer than 6 usable landmarks, a proxy too large for the grid, a GPU failure.
Result<FaceFitResult> fit_face_model(gpu::Context& context, const face::FaceModel& model,
                                     face::FaceModelGpu& model_gpu, const FaceFitInput& input,
                                     const FaceFitParams& params = {});

// The dense constraints' model vertices: every dense_stride-th of ICT's fitting set (the face without
// the ears, neck and scalp, where hair and clothing would pull the model away; else the face region)
// below params.forehead_limit_m above the brows.
std::vector<uint32_t> fit_dense_vertices(const face::FaceModel& model, const FaceFitParams& params);

// The model's vertices at `identity`/`expression` posed by `model_to_proxy` (render vertices).
std::vector<glm::dvec3> posed_model(const face::FaceModel& model, const std::vector<double>& identity,
                                    const std::vector<double>& expression, const glm::dmat4& model_to_proxy);

}  // namespace headon::facefit
