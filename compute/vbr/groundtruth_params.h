#pragma once
// Render parameters from the synthetic studio's ground truth (docs/synthetic.md), for rendering a
// sequence with tracking bypassed (self-reenactment, `headon render --groundtruth`).
//
// The rig's proxy space is the depth camera of body frame 0, and the studio's camera never moves,
// so a part's wanted motion (its rest geometry in proxy space → where it is in this frame) is
//   M_torso = torso_to_camera(frame) · torso_to_camera(rest)⁻¹,  M_head = head_to_camera(frame) · head_to_camera(rest)⁻¹
// with "rest" the truth of body frame 0 (rig.json "groundtruth_rest"); body::fit_pose turns the two
// into joint rotations on the rig's skeleton. Expression: the truth's weights as they are (the rig's
// morph targets are in the face model's order, as the studio's). Gaze: closed when the truth says
// closed, else its class when it has one (eye calibration), else — free gaze (performance) — the
// nearest class by yaw/pitch when the caller gives the class directions, else −1.
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "compute/body/pose_fit.h"
#include "compute/vbr/render_params.h"
#include "engine/io/rig_types.h"
#include "engine/io/sequence.h"

namespace headon::vbr {

// A gaze class's target direction (eyes.json classes: id, yaw_deg, pitch_deg; not the closed one).
struct GazeDirection {
    int class_id = 0;
    double yaw_deg = 0, pitch_deg = 0;
};

// The class nearest to (yaw, pitch) in the (yaw, pitch) plane (the classes are a grid in these
// angles, eyes.json); −1 when there are none. Shared with the gaze tracker (compute/gaze).
int nearest_gaze_class(const std::vector<GazeDirection>& classes, double yaw_deg, double pitch_deg);

struct GroundTruthParamsOptions {
    std::vector<GazeDirection> gaze_classes;  // empty: free gaze gives −1
    body::PoseFitOptions pose_fit;
};

// Per frame, what the mapping onto the rig's skeleton could not reproduce.
struct GroundTruthParamsReport {
    std::vector<double> head_residual_m;  // fit_pose's head translation residual
};

// Errors name the sequence folder and the frame: no ground truth, a frame without head_pose.head_to_camera
// or torso_pose.torso_to_camera in the depth camera, without an expression of `expression_count`
// finite weights in [0, 1], a malformed gaze.
Result<std::vector<FrameParams>> params_from_groundtruth(const io::Sequence& seq, const io::Skeleton& skeleton,
                                                         const glm::dmat4& rest_head_to_camera,
                                                         const glm::dmat4& rest_torso_to_camera, size_t expression_count,
                                                         const GroundTruthParamsOptions& options = {},
                                                         GroundTruthParamsReport* report = nullptr);

}  // namespace headon::vbr
