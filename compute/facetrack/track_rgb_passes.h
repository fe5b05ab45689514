#pragma once
// The face tracker's iterations in RGB-only mode (no depth; issue 11's RGB-only mode). One
// Levenberg–Marquardt iteration is
//
//   face.blendshapes(_window), face.*_normals   the model at the candidate coefficients
//   facetrack.landmarks_2d.s<S>.i<I>            the 68 landmarks as point-to-ray / contour constraints (new)
//   facetrack.photometric.s<S>.i<I>             the dense photometric term (new; stages with a photometric
//                                               weight, once the albedo exists: photometric_model.h)
//   facefit.jacobian / normal_equations / gram_sum / solve .r.s<S>.i<I>
//                                               the face fit's passes, unchanged
//
// so a frame is one submission, as in RGB-D mode (track_passes.h). CPU reference of the new kernel:
// track_reference.h (landmark_2d_constraints).
#include <cstdint>
#include <string>
#include <vector>

#include "common/facetrack_interface.h"
#include "compute/facefit/facefit_passes.h"
#include "compute/facetrack/track_params.h"
#include "compute/landmarks/face_landmarks.h"
#include "engine/util/camera.h"

namespace headon::facetrack {

// The 68 detected landmarks as the kernel's records at unit weight (× the stage's
// landmark_px_weight later): 0–16, the jaw, are contour landmarks at jaw_weight_fraction, their
// tangent from their neighbours along the contour; a non-finite point gets weight 0.
std::vector<shader::TrackLandmark2d> landmark_2d_records(const landmarks::LandmarkPoints& points,
                                                         const FaceTrackParams& params);

shader::TrackLandmark2dPush landmark_2d_push(const Intrinsics& camera, uint32_t landmark_count, uint32_t first_vertex,
                                             const FaceTrackParams& params);

// Writes `push.landmark_count` FitConstraints into a new buffer of `constraint_count` (≥ that;
// 0: just those).
graph::BufferHandle add_track_landmarks_2d(graph::FrameGraph& graph, graph::BufferHandle state,
                                           graph::BufferHandle positions, graph::BufferHandle constraint_vertices,
                                           graph::BufferHandle landmarks, const shader::TrackLandmark2dPush& push,
                                           const std::string& suffix, uint32_t constraint_count = 0);

// The photometric kernel's push: `weight` is the stage's photometric_weight (energy per (1 %)² of
// RMS intensity residual), normalised by the 3 · vertex_count constraints.
shader::TrackPhotometricPush photometric_push(const Intrinsics& camera, uint32_t vertex_count, uint32_t first_vertex,
                                              uint32_t first_constraint, float weight, const FaceTrackParams& params);

// Writes 3 FitConstraints per photometric vertex into `constraints` from push.first_constraint on.
graph::BufferHandle add_track_photometric(graph::FrameGraph& graph, graph::BufferHandle state,
                                          graph::BufferHandle positions, graph::BufferHandle constraint_vertices,
                                          graph::BufferHandle appearance, graph::BufferHandle frame,
                                          graph::BufferHandle constraints, const shader::TrackPhotometricPush& push,
                                          const std::string& suffix);

struct RgbTrackProblem {
    graph::BufferHandle constraint_vertices;  // the 68 landmark vertices, then each photometric vertex 3 times
    std::vector<shader::TrackLandmark2d> landmarks;  // landmark_2d_records of this frame
    std::vector<float> start_coefficients;           // as TrackProblem::start_coefficients
    // The photometric term (none when photometric_count is 0): per vertex its appearance
    // (PhotometricModel::appearance), the frame's records (photometric_frame).
    uint32_t photometric_count = 0;
    std::vector<glm::vec4> appearance;
    const std::vector<glm::vec4>* frame_records = nullptr;
    int frame_width = 0, frame_height = 0;
};

// Every iteration of `stages` (their landmark_px_weight, iterations, prior_scale); `buffers` made for
// the layout `identity_free` implies (as add_face_tracking). Returns the last constraints.
graph::BufferHandle add_face_tracking_rgb(graph::FrameGraph& graph, const face::FaceModel& model,
                                          const face::FaceModelBuffers& model_buffers, const Intrinsics& camera,
                                          const RgbTrackProblem& problem, facefit::SolveBuffers& buffers,
                                          const std::vector<TrackStage>& stages, const FaceTrackParams& params,
                                          bool identity_free);

}  // namespace headon::facetrack
