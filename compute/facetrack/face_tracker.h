#pragma once
// The per-frame face tracker of issue 11 item 1, RGB-D mode: analysis by synthesis with the face
// model against the frame's depth (point-to-plane with a weak point-to-point term, projective
// matches) and the frame's 68 landmarks lifted to 3-D by the depth (the sparse term, weighted in the
// start stages only by default: track_params.h says why), solved by data-parallel Levenberg–Marquardt
// on the GPU (track_passes.h), one frame graph and one submission per frame.
//
// Unknowns per frame: the rigid head pose and the 53 expression weights (bounded to [0, 1]). The
// identity is estimated over the first `identity_frames` tracked frames — free in the same solve,
// under its statistical prior, each frame starting from the last one's estimate — and then fixed.
// The previous frame's parameters are the start of the next; the first frame, and the frame after
// a loss, start from the current identity's landmark vertices rigidly aligned to the lifted
// landmarks (a loss: too few dense matches after the solve, or no landmarks to start from).
//
// RGB-only mode (FaceTrackParams::rgb_only, for ordinary webcams): no depth is read; the 68 landmarks
// are fitted in 2-D (track_rgb_passes.h: reprojection, the jaw only across its contour), the start
// and restart are PnP of the current identity's landmark vertices (landmark_start.h), and a frame is
// lost when no face was detected or the model's landmarks stay farther than rgb_max_landmark_px
// from the detected ones after the solve. The identity is held at the mean there by default
// (rgb_identity_frames: 2-D landmarks cannot separate a face's size from its distance).
//
// With the colour (the three-argument track), RGB-only mode adds the dense photometric term once the
// albedo exists (photometric_model.h: albedo from the first frames, SH lighting per frame).
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "compute/common/persistent_buffer.h"
#include "compute/face/blendshape_passes.h"
#include "compute/facetrack/photometric_model.h"
#include "compute/facetrack/track_params.h"
#include "compute/landmarks/face_landmarks.h"
#include "engine/gpu/context.h"
#include "engine/graph/transient_pool.h"
#include "engine/util/camera.h"
#include "engine/util/image.h"

namespace headon::facetrack {

struct TrackedFace {
    bool tracked = false;    // false: lost (parameters are the last good ones, or none yet)
    bool restarted = false;  // this frame started from the landmarks
    glm::dmat4 model_to_camera{1.0};
    std::vector<double> identity, expression;
    uint32_t dense_count = 0, dense_kept = 0;  // of the last evaluation
    size_t landmarks_lifted = 0;
    double landmark_px = 0;  // RGB-only: mean reprojection error of landmarks 17–67 after the solve
    uint32_t photometric_count = 0;  // RGB-only: photometric vertices with an appearance this frame (0: term off)
    double energy = 0;
    double gpu_ms = 0, wall_ms = 0;
    std::vector<std::pair<std::string, double>> pass_ms;  // GPU time per kind of pass
    std::string lost_reason;                               // why the frame is lost
};

class FaceTracker {
public:
    // `model_gpu` must outlive the tracker. `depth` is the depth camera; landmarks are given in its
    // pixels (registered colour and depth); in RGB-only mode it is the colour camera. Errors: invalid
    // intrinsics or parameters, no stages.
    static Result<std::unique_ptr<FaceTracker>> create(gpu::Context& context, const face::FaceModel& model,
                                                       face::FaceModelGpu& model_gpu, const Intrinsics& depth,
                                                       const FaceTrackParams& params = {});

    // One frame: its depth (the camera's size, millimetres) and its landmarks when a detector found
    // the face (nullopt: none). Errors: a frame of another size, a GPU failure.
    Result<TrackedFace> track(const Image<uint16_t>& depth_mm, const std::optional<landmarks::LandmarkPoints>& points);
    // The same with the frame's colour (the camera's size), which RGB-only mode's photometric term reads.
    Result<TrackedFace> track(const Image<glm::u8vec3>& colour, const Image<uint16_t>& depth_mm,
                              const std::optional<landmarks::LandmarkPoints>& points);

    // Forget the track (the next frame starts from its landmarks); the identity is kept.
    void reset() { m_tracking = false; }
    int identity_frames_done() const { return m_identity_frames; }

private:
    FaceTracker(gpu::Context& context, const face::FaceModel& model, face::FaceModelGpu& model_gpu,
                const Intrinsics& depth, const FaceTrackParams& params);
    std::optional<glm::dmat4> rigid_start(const std::vector<glm::vec4>& lifted) const;
    Result<TrackedFace> track_rgb(const Image<glm::u8vec3>* colour, const std::optional<landmarks::LandmarkPoints>& points);
    // Model-space positions of the 68 landmark vertices at the current coefficients.
    std::vector<glm::dvec3> landmark_positions() const;
    // Mean distance of the model's landmarks 17–67, at the current parameters, to `points` (px).
    double landmark_error_px(const landmarks::LandmarkPoints& points) const;
    // Fills the parameters the tracker holds (this frame's when tracked, else the last good ones).
    TrackedFace& finish(TrackedFace& out, std::chrono::steady_clock::time_point wall_start) const;

    gpu::Context& m_context;
    const face::FaceModel& m_model;
    face::FaceModelGpu& m_model_gpu;
    Intrinsics m_depth;
    FaceTrackParams m_params;
    graph::TransientPool m_pool;
    std::vector<uint32_t> m_dense, m_landmark_vertices;  // landmark vertices: iBUG 17–67 (the jaw contour is not a fixed point)
    std::optional<passes::PersistentBuffer> m_constraint_vertices;  // m_dense, then m_landmark_vertices (RGB-only: the 68, then each photometric vertex 3 times)
    std::unique_ptr<PhotometricModel> m_photometric;                // RGB-only
    bool m_tracking = false;
    int m_identity_frames = 0;
    glm::dmat4 m_pose{1.0};
    std::vector<float> m_coefficients;  // HEADON_FACE_MAX_TARGETS: identity, then expressions
};

// The 68 landmarks lifted into the depth camera: per landmark 17–67 (jaw contour excluded), the
// median depth of the valid pixels in a (2·radius+1)² window at its pixel, back-projected; w = 1
// where lifted, 0 where not. Exposed for tests.
std::vector<glm::vec4> lift_landmarks_by_depth(const landmarks::LandmarkPoints& points, const Image<uint16_t>& depth_mm,
                                               const Intrinsics& depth, int radius = 2, double depth_scale = 0.001);

}  // namespace headon::facetrack
