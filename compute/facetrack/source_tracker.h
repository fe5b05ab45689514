#pragma once
// The source actor tracked per frame (paper §6.1, issue 11): the face (face_tracker.h: head pose and
// 53 expression weights), the torso (compute/body/torso_tracker.h: its proxy from the first frames,
// then ICP) and the gaze and blinks (compute/gaze/gaze_estimator.h), in that order, each stage
// feeding the next: the torso's neck line comes from this frame's landmarks (or, without them, from
// the tracked face's own landmark vertices), the gaze is measured in the tracked head's frame.
#include <memory>
#include <optional>

#include "compute/body/torso_tracker.h"
#include "compute/facetrack/face_tracker.h"
#include "compute/gaze/gaze_estimator.h"

namespace headon::facetrack {

struct SourceTrackerParams {
    // RGB-only (an ordinary webcam): the face from the colour's landmarks alone (face.rgb_only is set
    // with it), the gaze as before, no torso (its proxy and ICP need depth).
    bool rgb_only = false;
    FaceTrackParams face;
    body::TorsoParams torso;
    gaze::GazeParams gaze;
};

struct SourceFrame {
    TrackedFace face;
    bool torso_building = false;           // the frame went into the torso proxy (its pose: the rest)
    std::optional<body::TorsoStep> torso;  // tracked frames; nullopt while building or without a neck line
    std::optional<gaze::GazeEstimate> gaze;  // where the face was tracked and landmarks were found
    std::string torso_problem;             // why the torso has no pose this frame
    double torso_ms = 0, gaze_ms = 0;      // wall time of the two stages (the face's is face.wall_ms)
};

class SourceTracker {
public:
    // `model_gpu` must outlive the tracker; `camera`: registered colour and depth.
    static Result<std::unique_ptr<SourceTracker>> create(gpu::Context& context, const face::FaceModel& model,
                                                         face::FaceModelGpu& model_gpu, const Intrinsics& camera,
                                                         const SourceTrackerParams& params = {});
    void set_gaze_classes(gaze::GazeClasses classes) { m_gaze->set_classes(std::move(classes)); }

    // One frame: colour and depth (the camera's size; in RGB-only mode the depth is not read and may be
    // empty, 0×0) and the frame's landmarks (nullopt: none found).
    // Errors: frames of another size, GPU failures. A face that is not found is not an error (the
    // frame is marked lost), nor a torso proxy that cannot be built yet (retried on later frames).
    Result<SourceFrame> track(const Image<glm::u8vec3>& colour, const Image<uint16_t>& depth_mm,
                              const std::optional<landmarks::LandmarkPoints>& points);

private:
    SourceTracker(const face::FaceModel& model, const Intrinsics& camera, bool rgb_only)
        : m_model(model), m_camera(camera), m_rgb_only(rgb_only) {}
    // The torso's step of a frame (RGB-D only): errors are GPU failures; the rest goes into out.torso_problem.
    Result<void> track_torso(const Image<uint16_t>& depth_mm, const std::optional<landmarks::LandmarkPoints>& points,
                             SourceFrame& out);

    const face::FaceModel& m_model;
    Intrinsics m_camera;
    bool m_rgb_only = false;
    std::unique_ptr<FaceTracker> m_face;
    std::unique_ptr<body::TorsoTracker> m_torso;  // none in RGB-only mode
    std::unique_ptr<gaze::GazeEstimator> m_gaze;
};

}  // namespace headon::facetrack
