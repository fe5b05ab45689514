#pragma once
// The face tracker's iterations in RGB-only mode (no depth; issue 11's RGB-only mode). One
// Levenberg–Marquardt iteration is
//
//   face.blendshapes(_window), face.*_normals   the model at the candidate coefficients
//   facetrack.landmarks_2d.s<S>.i<I>            the 68 landmarks as point-to-ray / contour constraints (new)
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

// Writes `push.landmark_count` FitConstraints (a new buffer).
graph::BufferHandle add_track_landmarks_2d(graph::FrameGraph& graph, graph::BufferHandle state,
                                           graph::BufferHandle positions, graph::BufferHandle constraint_vertices,
                                           graph::BufferHandle landmarks, const shader::TrackLandmark2dPush& push,
                                           const std::string& suffix);

struct RgbTrackProblem {
    graph::BufferHandle constraint_vertices;  // the 68 landmark vertices
    std::vector<shader::TrackLandmark2d> landmarks;  // landmark_2d_records of this frame
    std::vector<float> start_coefficients;           // as TrackProblem::start_coefficients
};

// Every iteration of `stages` (their landmark_px_weight, iterations, prior_scale); `buffers` made for
// the layout `identity_free` implies (as add_face_tracking). Returns the last constraints.
graph::BufferHandle add_face_tracking_rgb(graph::FrameGraph& graph, const face::FaceModel& model,
                                          const face::FaceModelBuffers& model_buffers, const Intrinsics& camera,
                                          const RgbTrackProblem& problem, facefit::SolveBuffers& buffers,
                                          const std::vector<TrackStage>& stages, const FaceTrackParams& params,
                                          bool identity_free);

}  // namespace headon::facetrack
