#pragma once
// The synthetic actor studio (issue 4 item 4): actor + scenario + sensor → a sequence folder in
// the engine's format (docs/formats.md, written atomically by io::SequenceWriter) with complete
// per-frame ground truth. Layout and fields: docs/synthetic.md. In short:
//   color/NNNNNN.png, depth/NNNNNN.png      the sensor's images (registered: one camera, static,
//                                           camera_to_world = identity)
//   groundtruth/groundtruth.json            per frame: camera_to_world, head_pose, torso_pose,
//                                           expression, gaze, eye_closure, landmarks_2d/3d (+ visible),
//                                           pupils_2d/3d, masks.foreground, mesh (frame 0 or all)
//   groundtruth/masks/NNNNNN_foreground.png 8-bit, 255 where the actor was rendered
//   groundtruth/meshes/NNNNNN.ply           the posed actor (head, hair, eyes, body), camera frame
//   groundtruth/actor.json                  seed, identity, appearance, lighting, sensor, skeleton
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "compute/face/face_model.h"
#include "compute/synth/scenario.h"
#include "compute/synth/sensor.h"
#include "engine/gpu/context.h"
#include "engine/util/result.h"

namespace headon::synth {

struct StudioOptions {
    uint64_t seed = 0;
    Scenario scenario = Scenario::body_calibration;
    std::filesystem::path out;
    uint32_t frames = 0;               // 0: the scenario's default duration at fps
    double fps = 30.0;
    SensorModel sensor = *sensor_preset("xtion");
    bool all_meshes = false;           // a PLY for every frame, not just frame 0
    bool overwrite = false;
    std::optional<std::filesystem::path> contact_sheet;  // also write a contact sheet PNG
    int texture_scale_down = 1;        // 1: full-size textures
    // Called after each frame (frames done, total); at most whatever the caller prints.
    std::function<void(uint32_t, uint32_t)> progress;
};

// Limits checked before anything is written.
inline constexpr uint32_t k_max_frames = 100000;
inline constexpr double k_max_fps = 240.0;

struct StudioReport {
    uint32_t frames = 0;
    double seconds = 0;        // wall time of the whole run (set-up included)
    double setup_seconds = 0;  // actor, textures, GPU upload
    double render_ms = 0;      // per frame: the frame graph (GPU evaluation, raster, readback), mean
    double gpu_ms = 0;         // per frame: sum of the graph's pass timestamps, mean
    double pose_ms = 0;        // per frame: CPU posing of hair, body, ground-truth points
    double sensor_ms = 0;      // per frame: depth and colour noise
    double write_ms = 0;       // per frame: PNG encoding and files (overlapped with the next frame's rendering)
    std::map<std::string, double> pass_ms;  // per frame: each GPU pass (timestamps), mean
};

uint32_t frame_count(const StudioOptions& options);

Result<StudioReport> write_synthetic_sequence(gpu::Context& context, const face::FaceModel& model,
                                              const StudioOptions& options);

}  // namespace headon::synth
