#pragma once
// Eye calibration (paper §4.1, eye part; issue 9 item 8): from the eye-calibration recording and
// the fused proxy of the body calibration, the head pose of every frame (ICP against the proxy,
// proxy_tracker.h), the gaze class of every frame (the protocol's fixation targets in order plus
// a closed-eye class, found in the images: gaze_segmentation.h) and one eye texture per class
// (eye_textures.h). `headon eyes` is a thin command over this; `headon calibrate` calls it directly.
//
// Order of work: the first frame's pose is searched from every k-th body pose (the eye recording
// is another session, so the person is not where the first body frame had them), keeping the
// start whose aligned proxy agrees best with the depth; later frames start from the previous
// frame's pose. The eye crop is placed once, from dlib's eye landmarks on the first frame lifted
// onto the proxy, and then moves with the head pose.
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include <glm/ext/matrix_double4x4.hpp>
#include <nlohmann/json.hpp>

#include "compute/eyes/eye_crop.h"
#include "compute/eyes/gaze_segmentation.h"
#include "compute/icp/proxy_tracker.h"
#include "compute/landmarks/landmark_detector.h"
#include "engine/gpu/context.h"

namespace headon::eyes {

// The protocol's targets: a grid shown row by row from the top left (the studio's eye-calibration).
struct GazeGrid {
    int columns = 5, rows = 3;
    double yaw_min_deg = -20, yaw_max_deg = 20, pitch_top_deg = 10, pitch_bottom_deg = -10;
    int count() const { return columns * rows; }
    double yaw_deg(int k) const { return yaw_min_deg + (yaw_max_deg - yaw_min_deg) * (k % columns) / std::max(1, columns - 1); }
    double pitch_deg(int k) const { return pitch_top_deg + (pitch_bottom_deg - pitch_top_deg) * (k / columns) / std::max(1, rows - 1); }
};

struct EyeCalibrationParams {
    icp::ProxyTrackerParams tracker;
    GazeGrid grid;
    GazeSegmentationParams gaze;  // gaze.fixations is set from the grid
    int start_candidates = 10;    // body poses tried as the first frame's start
    // The aligned proxy must agree with the frame's depth (fraction of its drawn pixels within
    // tracker.agreement_m) at least this much, else the recording is not of the proxy's person.
    // Measured at 5 mm (docs/accuracy.md, "Eye calibration"): the actor's own proxy 99.5–99.7 %,
    // another actor's 49–71 %; the bar sits between, clear of both.
    double min_agreement = 0.9;
    int crop_width = 128;
};

struct EyeCalibrationInput {
    std::filesystem::path sequence;    // the eye-calibration sequence folder
    std::filesystem::path proxy;       // the proxy PLY; its body poses in <stem>.poses.txt
    // Or the proxy in memory (`headon calibrate` has just fused it): when set, `proxy` is not read.
    const io::TriangleMesh* proxy_mesh = nullptr;
    std::vector<glm::dmat4> body_camera_to_proxy;  // with proxy_mesh: the body frames' poses
    std::optional<std::filesystem::path> body;  // the body-calibration sequence: its camera must match
    bool groundtruth = false;          // evaluate against the sequences' synthetic ground truth (needs body)
};

struct EyeClass {
    int id = 0;                        // 0..K−1 targets, K closed
    bool closed = false;
    double yaw_deg = 0, pitch_deg = 0; // the target's (0 for closed)
    std::vector<size_t> frames;        // frames whose crops made the texture
    Image<glm::u8vec3> texture;
};

struct EyeCalibration {
    std::vector<glm::dmat4> camera_from_proxy;  // per frame
    std::vector<icp::ProxyAlignment> alignments;     // per frame
    size_t start_candidate = 0;                 // index of the body pose the search kept
    EyeCropGeometry crop;
    GazeSegmentation gaze;
    std::vector<EyeClass> classes;              // K + 1
    nlohmann::json evaluation;                  // with groundtruth: gaze_class_accuracy, pose errors, …
    nlohmann::json seconds;                     // per stage
};

// (stage, done, total, details) for a progress line.
using EyeProgress = std::function<void(const char* stage, size_t done, size_t total, const std::string& details)>;

// Errors name the file or the reason: a missing proxy or poses file, a truncated frame, an eye
// sequence of another camera than the body's ("intrinsics/size differ"), a person who does not
// match the proxy ("eye sequence does not match the proxy"), no face found in the first frame.
Result<EyeCalibration> calibrate_eyes(gpu::Context& context, landmarks::LandmarkDetector& detector,
                                      const EyeCalibrationInput& input, const EyeCalibrationParams& params = {},
                                      const EyeProgress& progress = {});

// The index written as eyes.json (version, crop geometry, classes with their frames, and the
// per-frame labels and poses).
nlohmann::json eye_index_json(const EyeCalibration& calibration, const GazeGrid& grid);

// The output folder: class_NN.png per class, eyes.json; atomically (eye_textures.h).
Result<void> write_eye_calibration(const std::filesystem::path& dir, const EyeCalibration& calibration,
                                   const GazeGrid& grid);

// The class textures in the grid's layout, the closed one in a row below, scaled ×2.
Image<glm::u8vec3> eye_class_picture(const EyeCalibration& calibration, const GazeGrid& grid);

}  // namespace headon::eyes
