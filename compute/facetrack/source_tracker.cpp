#include "compute/facetrack/source_tracker.h"

#include <chrono>

#include "compute/facetrack/track_eval.h"

namespace headon::facetrack {

Result<std::unique_ptr<SourceTracker>> SourceTracker::create(gpu::Context& context, const face::FaceModel& model,
                                                             face::FaceModelGpu& model_gpu, const Intrinsics& camera,
                                                             const SourceTrackerParams& params) {
    const bool rgb_only = params.rgb_only || params.face.rgb_only;
    std::unique_ptr<SourceTracker> t(new SourceTracker(model, camera, rgb_only));
    FaceTrackParams face_params = params.face;
    face_params.rgb_only = rgb_only;
    auto face = FaceTracker::create(context, model, model_gpu, camera, face_params);
    if (!face) return face.error();
    t->m_face = std::move(*face);
    if (!rgb_only) {
        auto torso = body::TorsoTracker::create(context, camera, params.torso);
        if (!torso) return torso.error();
        t->m_torso = std::move(*torso);
    }
    auto gaze = gaze::GazeEstimator::create(context, camera.width, camera.height, params.gaze);
    if (!gaze) return gaze.error();
    t->m_gaze = std::move(*gaze);
    return t;
}

Result<SourceFrame> SourceTracker::track(const Image<glm::u8vec3>& colour, const Image<uint16_t>& depth_mm,
                                         const std::optional<landmarks::LandmarkPoints>& points) {
    // RGB-only: the colour is the only frame the camera's intrinsics describe (RGB-D: the face
    // tracker checks the depth's size).
    if (m_rgb_only && (colour.width != m_camera.width || colour.height != m_camera.height))
        return make_error("source tracking: a colour frame of " + std::to_string(colour.width) + "x" +
                          std::to_string(colour.height) + ", the camera is " + std::to_string(m_camera.width) + "x" +
                          std::to_string(m_camera.height));
    SourceFrame out;
    auto face = m_rgb_only ? m_face->track(colour, depth_mm, points) : m_face->track(depth_mm, points);
    if (!face) return face.error();
    out.face = std::move(*face);

    auto stage_start = std::chrono::steady_clock::now();
    auto ms_since = [](std::chrono::steady_clock::time_point t) {
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
    };
    if (m_rgb_only) {
        out.torso_problem = "RGB-only: no depth, so no torso proxy and no torso ICP";
    } else if (auto problem = track_torso(depth_mm, points, out); !problem) {
        return problem.error();
    }
    out.torso_ms = ms_since(stage_start);

    stage_start = std::chrono::steady_clock::now();
    if (points && out.face.tracked) {
        auto g = m_gaze->estimate(colour, *points, out.face.model_to_camera, m_camera);
        if (!g) return g.error();
        out.gaze = *g;
    }
    out.gaze_ms = ms_since(stage_start);
    return out;
}

Result<void> SourceTracker::track_torso(const Image<uint16_t>& depth_mm,
                                        const std::optional<landmarks::LandmarkPoints>& points, SourceFrame& out) {
    // The neck line: this frame's landmarks, else the tracked face's own.
    std::optional<landmarks::LandmarkPoints> neck_points = points;
    if (!neck_points && out.face.tracked) neck_points = project_model_landmarks(m_model, out.face, m_camera);
    if (!neck_points) {
        out.torso_problem = "no face to place the neck line";
    } else if (auto neck = body::neck_line_from_landmarks(*neck_points); !neck) {
        out.torso_problem = neck.error().reason;
    } else if (m_torso->building()) {
        // A proxy that cannot be built from these frames yet is not fatal to the face and gaze.
        if (auto added = m_torso->add_calibration_frame(depth_mm, *neck); !added)
            out.torso_problem = added.error().reason;
        else
            out.torso_building = true;
    } else {
        auto step = m_torso->track(depth_mm, *neck);
        if (!step) return step.error();
        out.torso = *step;
    }
    return {};
}

}  // namespace headon::facetrack
