#pragma once
// What the actor does in each frame of a scenario (issue 4 item 4):
//   body-calibration  on a swivel chair, the rigid actor turns −90° → +90° about the vertical axis
//                     through the torso joint (eased at both ends); neutral face, eyes open,
//                     gaze straight ahead. The turn always spans the whole sequence.
//   eye-calibration   head and body still; the gaze follows a dot over a 5 × 3 grid (yaw −20…20°,
//                     pitch −10…10°, row by row), a quick saccade into each point then a fixation,
//                     with four blinks; the grid always spans the whole sequence.
//   performance       talking: jaw and lip shapes in syllable rhythm within phrases, smiles, brow
//                     raises, blinks every 2–5 s, gaze saccades, head and torso motion. Real time:
//                     N frames show the first N / fps seconds.
//   background        the empty scene (no actor).
// Everything is a function of (seed, frame index, frame count, fps).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "compute/synth/actor_geometry.h"

namespace headon::synth {

enum class Scenario { body_calibration, eye_calibration, performance, background };

std::optional<Scenario> parse_scenario(const std::string& name);
const char* scenario_name(Scenario scenario);
// Frames at 30 fps: 10 s, 20 s, 10 s, 1 s.
double default_duration_s(Scenario scenario);

struct FrameState {
    bool actor = true;                         // false in `background`
    glm::dmat4 torso_to_camera{1.0};           // the torso frame (Skeleton::torso, head-frame axes)
    glm::dvec3 neck_rotation{0.0};             // axis-angle (rad), relative to the torso, about Skeleton::neck
    glm::dvec3 head_rotation{0.0};             // axis-angle (rad), relative to the neck, about Skeleton::head
    std::vector<float> expression;             // model.expression_count weights in [0, 1]
    double gaze_yaw_deg = 0, gaze_pitch_deg = 0;  // relative to the head: yaw toward +x (the subject's
                                                  // left), pitch up (−y)
    int gaze_class = -1;                       // eye-calibration: the grid point fixated (0…14), else −1
    std::array<double, 2> eye_closure{0, 0};   // left, right (the subject's), 0 open … 1 closed
};

// Where the actor sits: the torso frame of a frontal actor whose head origin is at
// (0, head_y, head_z) in the camera frame.
glm::dmat4 rest_torso_to_camera(const Skeleton& skeleton, double head_y = -0.045, double head_z = 0.8);

// State of frame `index` of `count` (count ≥ 1). `expression_names`: the model's expression order
// (ARKit names, e.g. "jawOpen").
FrameState animate(Scenario scenario, uint64_t seed, uint32_t index, uint32_t count, double fps,
                   const std::vector<std::string>& expression_names, const Skeleton& skeleton);

// Bone poses from a state (rest head frame → camera).
BonePoses bone_poses(const FrameState& state, const Skeleton& skeleton);

// Rotation that turns the rest optical axis −z to the gaze direction (yaw, pitch).
glm::dmat3 gaze_rotation(double yaw_deg, double pitch_deg);

}  // namespace headon::synth
