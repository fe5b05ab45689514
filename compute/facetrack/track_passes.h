#pragma once
// The face tracker's iterations as frame-graph passes (paper §6.1.1, with the depth terms and the
// sparse landmark term; issue 11 item 1). One Levenberg–Marquardt iteration is
//
//   face.blendshapes, face.*_normals         the model at the candidate coefficients (compute/face)
//   facetrack.correspondences.s<S>.i<I>      projective matches in the frame's depth level (new here)
//   facefit.jacobian / normal_equations / gram_sum / solve .t.s<S>.i<I>
//                                            the face fit's passes, unchanged, with the identity
//                                            frozen once it is estimated (FitSolvePush::frozen_targets)
//
// so nothing waits for the CPU between iterations; a frame is one submission. The CPU reference of
// the new kernel is track_reference.h.
#include <cstdint>
#include <string>
#include <vector>

#include "common/facetrack_interface.h"
#include "compute/depth/depth_passes.h"
#include "compute/facefit/facefit_passes.h"
#include "compute/facetrack/track_params.h"

namespace headon::facetrack {

// The dense constraints' model vertices (the face fit's rule: every dense_stride-th of ICT's
// fitting set up to forehead_limit_m above the brows).
std::vector<uint32_t> track_dense_vertices(const face::FaceModel& model, const FaceTrackParams& params);

// The Levenberg–Marquardt solve's push constants of one stage, for both modes: the priors scaled by
// the stage, the expressions held near neutral while the identity is free, the identity frozen after.
shader::FitSolvePush stage_solve_push(const face::FaceModel& model, const FaceTrackParams& params, const TrackStage& stage,
                                      bool identity_free, const facefit::FitLayout& layout);

shader::TrackCorrespondencePush correspondence_push(const depth::PyramidLevel& level, uint32_t dense_count,
                                                    uint32_t landmark_count, const TrackStage& stage,
                                                    const FaceTrackParams& params);

graph::BufferHandle add_track_correspondences(graph::FrameGraph& graph, graph::BufferHandle state,
                                              const face::FaceMesh& mesh, graph::BufferHandle constraint_vertices,
                                              graph::BufferHandle surface, graph::BufferHandle landmarks,
                                              const shader::TrackCorrespondencePush& push, const std::string& suffix);

// What one frame's solve works on.
struct TrackProblem {
    graph::BufferHandle constraint_vertices;  // dense vertices, then the landmark vertices
    uint32_t dense_count = 0, landmark_count = 0;
    std::vector<glm::vec4> landmarks;  // per landmark vertex: lifted target xyz, w = relative weight (0: unused)
    // The coefficients the frame starts from (HEADON_FACE_MAX_TARGETS): with the identity fixed the
    // targets before the expressions' window are evaluated once, as the base mesh of every iteration.
    std::vector<float> start_coefficients;
};

// Every iteration of `stages` against `pyramid`; `identity_free` lets the identity move (the first
// frames: the face fit's full rows), else the rows hold only the expressions' window
// (facefit::tracker_fit_layout). `buffers` must have been made for that layout. On return buffers.state holds the best evaluated parameters. Returns the last
// correspondences (at the accepted parameters: the kept count says whether the face was found).
graph::BufferHandle add_face_tracking(graph::FrameGraph& graph, const face::FaceModel& model,
                                      const face::FaceModelBuffers& model_buffers, const depth::DepthPyramid& pyramid,
                                      const TrackProblem& problem, facefit::SolveBuffers& buffers,
                                      const std::vector<TrackStage>& stages, const FaceTrackParams& params,
                                      bool identity_free);

}  // namespace headon::facetrack
