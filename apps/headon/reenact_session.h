#pragma once
// What `headon reenact` and `headon eval reenact` share: their common options, the rig, source and
// face model opened into a reenact::Reenactor, the source's frames with their landmarks, and the
// per-stage totals both report.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "apps/headon/commands.h"
#include "compute/facetrack/track_eval.h"
#include "compute/landmarks/dlib_landmarks.h"
#include "compute/landmarks/landmark_tracker.h"
#include "compute/reenact/reenactor.h"
#include "engine/io/sequence.h"

namespace headon::cli {

struct ReenactOptions {
    std::optional<std::string> rig_dir, source_dir, face_model_path;
    std::filesystem::path ict;
    std::string landmarks = "dlib";  // or "truth"
    std::optional<int64_t> frame_limit;
    bool rgb_only = false;  // --rgb-only: the source's depth is not used (always so for a video)
    reenact::ReenactParams params;
};

// Reads --rig, --source, --rgb-only, --frames, --smooth, --reference, --no-torso/--no-head/--no-expression/
// --no-gaze/--no-mouth, --landmarks, --face-model, --ict. Returns 0, or the exit status (2) after a message.
int read_reenact_options(Args& args, const char* command, ReenactOptions& options);

struct SourceInput {
    Image<glm::u8vec3> colour;
    Image<uint16_t> depth_mm;
    std::optional<landmarks::LandmarkPoints> landmarks;
};

struct ReenactSession {
    // `options.source_dir`: a sequence folder, or a video file (RGB-only, a 60° lens assumed).
    // Errors name the rig, the source or the model: a sequence without colour, an RGB-D one whose
    // colour and depth are not one camera, a video that cannot be opened, a rig that cannot be rendered.
    static Result<ReenactSession> open(gpu::Context& context, const ReenactOptions& options, const char* command);
    // Source frame `index` with its landmarks (a video: the next frame; indices must follow one
    // another). Errors name the frame's file, or the video and the frame where it ended early.
    Result<SourceInput> read(size_t index);

    std::unique_ptr<face::FaceModel> model;
    std::unique_ptr<face::FaceModelGpu> model_gpu;
    std::unique_ptr<io::RigBundle> rig;
    std::unique_ptr<io::Sequence> source;       // a sequence folder, or
    std::unique_ptr<cv::VideoCapture> video;    // a video file
    std::string source_name;                    // quoted, for messages
    bool rgb_only = false;
    bool assumed_intrinsics = false;
    std::unique_ptr<reenact::Reenactor> reenactor;
    Intrinsics source_camera;
    double source_fps = 0;  // from the timestamps; 0 for a single frame
    size_t frame_count = 0;
    std::vector<facetrack::FaceTruth> truth;  // with --landmarks truth
    std::unique_ptr<landmarks::LandmarkDetector> detector;
    std::optional<landmarks::LandmarkTracker> landmark_tracker;
};

// One output frame's line: its render parameters (docs/formats.md "Render parameters") with a
// "reenact" object (face tracked, stage times).
nlohmann::ordered_json reenact_line(const reenact::ReenactedFrame& frame);

// Per-stage means over the frames written.
struct StageTotals {
    size_t frames = 0, face_lost = 0;
    reenact::StageTimes sum;
    void add(const reenact::ReenactedFrame& frame);
    nlohmann::json json() const;
    std::string summary() const;
};

}  // namespace headon::cli
