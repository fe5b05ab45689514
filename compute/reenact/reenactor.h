#pragma once
// The reenactment of one source frame (issue 12, paper §6): the source tracked
// (compute/facetrack/source_tracker.h), its motion transferred onto the target rig
// (motion_transfer.h, optionally smoothed at one frame of latency: pose_smoothing.h), the target
// re-rendered by video-based rendering (compute/vbr/renderer.h), and in the renderer's graph the
// source's mouth interior (mouth_insertion.h) and the gaze class's eye texture (eye_insertion.h)
// inserted by Poisson blending.
//
// Not yet one frame graph: the tracker's stages and the renderer each submit their own, so the
// stages' times below are measured per stage (GPU timestamps of each graph, and wall time).
#include <memory>
#include <optional>

#include "compute/facetrack/source_tracker.h"
#include "compute/reenact/eye_insertion.h"
#include "compute/reenact/motion_transfer.h"
#include "compute/reenact/mouth_insertion.h"
#include "compute/reenact/pose_smoothing.h"
#include "compute/reenact/target_face.h"
#include "compute/vbr/renderer.h"

namespace headon::reenact {

struct ReenactParams {
    TransferReference reference = TransferReference::target_frontal;
    TransferToggles toggles;
    bool gaze = true;        // the rig's gaze class (or closed eyes) from the tracked gaze
    bool mouth = true;       // the source's mouth interior inserted (mouth_insertion.h)
    MouthInsertionParams mouth_insertion;
    EyeInsertionParams eye_insertion;  // with gaze on and a rig with eye classes
    bool smoothing = false;  // pose_smoothing.h: one frame of latency
    bool output_depth = false;  // ReenactedFrame::depth_mm (evaluation: re-tracking the output)
    facetrack::SourceTrackerParams tracking;
};

// Per stage, milliseconds: wall time on the CPU's clock around the stage, and the GPU's timestamps.
// The paper's Table 1 stages: face tracking (with gaze), body tracking, transfer, synthesis (the
// deformation and video-based rendering) and compositing (the mouth insertion); the last two share
// the renderer's graph, so they are split by its passes' GPU times.
struct StageTimes {
    double tracking_ms = 0, tracking_face_gpu_ms = 0;  // all of the source tracker; the face's GPU time
    double face_ms = 0, body_ms = 0, gaze_ms = 0;      // its stages' wall times
    double transfer_ms = 0;
    double synthesis_ms = 0, synthesis_gpu_ms = 0;     // the renderer's graph, wall and GPU (compositing included)
    double compositing_gpu_ms = 0;                     // its reenact.* and eyes.* passes (mouth, eyes)
    double total_ms() const { return tracking_ms + transfer_ms + synthesis_ms; }
};

struct ReenactedFrame {
    size_t source_frame = 0;           // the index given with the source frame
    vbr::FrameParams params;           // what the target was rendered with (frame = source_frame)
    TransferredPose transfer;
    bool face_tracked = false;
    bool mouth_inserted = false;       // the target's mouth was open and the source's lips were found
    bool eyes_inserted = false;        // a gaze class's (or the closed) eye texture was blended in
    std::string lost_reason;
    Image<glm::u8vec3> colour;         // the target, the rig's colour camera's size
    Image<uint16_t> depth_mm;          // with output_depth: the deformed proxy's depth there
    StageTimes times;
    graph::Profile synthesis_profile;  // the renderer's passes
    std::vector<std::pair<std::string, double>> tracking_pass_ms;  // the face tracker's GPU time per kind of pass
};

class Reenactor {
public:
    // `model_gpu` must outlive the reenactor; `source_camera`: the source's registered colour and
    // depth. Errors: the rig cannot be rendered or transferred onto (named), the tracker's set-up.
    static Result<std::unique_ptr<Reenactor>> create(gpu::Context& context, const face::FaceModel& model,
                                                     face::FaceModelGpu& model_gpu, const io::RigBundle& rig,
                                                     const Intrinsics& source_camera, const ReenactParams& params = {});

    // One source frame (index, colour, depth in millimetres, its landmarks if found). Returns the
    // frame that is ready: this one, or with smoothing the one before (none after the first).
    Result<std::optional<ReenactedFrame>> next(size_t index, const Image<glm::u8vec3>& colour, const Image<uint16_t>& depth_mm,
                                               const std::optional<landmarks::LandmarkPoints>& points);
    // The frame still held back by smoothing, once the source has ended.
    Result<std::optional<ReenactedFrame>> finish();

    const io::RigBundle& rig() const { return m_rig; }

private:
    Reenactor(gpu::Context& context, const io::RigBundle& rig, const ReenactParams& params, MotionTransfer transfer)
        : m_context(context), m_rig(rig), m_params(params), m_transfer(std::move(transfer)), m_pool(context) {}
    // A frame tracked and transferred, with what its mouth insertion needs from the source.
    struct Pending {
        ReenactedFrame frame;
        Image<glm::u8vec3> source;           // kept only with the mouth on
        std::optional<LipPolygon> source_lips;
    };
    // The oldest pending frame rendered with `ready` (its parameters, smoothed or not), if any.
    Result<std::optional<ReenactedFrame>> render_next(const std::optional<vbr::FrameParams>& ready);
    Result<ReenactedFrame> render(Pending pending);

    gpu::Context& m_context;
    io::RigBundle m_rig;
    ReenactParams m_params;
    Intrinsics m_source_camera;
    MotionTransfer m_transfer;
    graph::TransientPool m_pool;
    std::unique_ptr<facetrack::SourceTracker> m_tracker;
    std::unique_ptr<vbr::Renderer> m_renderer;
    PoseSmoother m_smoother;
    std::deque<Pending> m_pending;  // with smoothing: tracked and transferred, not yet rendered
    std::optional<TargetFace> m_target_face;
    std::optional<MouthInsertion> m_mouth;
    std::unique_ptr<EyeInsertion> m_eyes;
};

}  // namespace headon::reenact
