#pragma once
// The per-frame render parameters (docs/formats.md "Render parameters"): one JSON object per line,
// what `headon render --params` reads and what source tracking (and groundtruth_params.h) writes.
//   {"frame": 0, "timestamp_us": 0, "expression": [53 weights in 0…1, the rig's morph-target order],
//    "torso": {"rotation": [rx, ry, rz], "translation_m": [tx, ty, tz]},
//    "neck": {"rotation": [...]}, "head": {"rotation": [...]},
//    "gaze": {"class": 3} | {"closed": true}        (optional: absent = eyes as in the retrieved frames)}
// Rotations are axis-angle (radians, proxy-space axes) about each joint's rest position; the torso
// translation is applied after its rotation (RigPose::root = T(t)). Unknown fields are ignored, so
// a writer may add its own (a tracker's confidence) without breaking readers.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "compute/body/deform_reference.h"
#include "engine/util/result.h"

namespace headon::vbr {

struct FrameParams {
    size_t frame = 0;
    int64_t timestamp_us = 0;
    body::RigPose pose;  // rotations[torso/neck/head], root = translate(torso.translation_m), expression
    int gaze_class = -1;  // −1: no class asked for
    bool eyes_closed = false;
};

// Errors name the file and the 1-based line: not JSON, a missing field, a wrong type, an expression
// of another length than `expression_count`, a weight outside [0, 1] (1e-6 slack, then clamped), a
// rotation angle > π, a non-finite number, frames not strictly increasing, a gaze class outside
// [0, class_count), a gaze both closed and of a class, an empty file. Blank lines are skipped.
Result<std::vector<FrameParams>> read_render_params(const std::filesystem::path& file, size_t expression_count,
                                                    int class_count);

// One frame's line as the writer writes it (no checks), for writers that add fields of their own.
nlohmann::ordered_json render_params_json(const FrameParams& frame);

// Atomic (engine/io/atomic_file.h). Refuses, naming the frame, what the reader would refuse and what
// the format cannot hold: no frames, a root with a rotation, both a gaze class and closed eyes.
Result<void> write_render_params(const std::filesystem::path& file, const std::vector<FrameParams>& frames);

}  // namespace headon::vbr
