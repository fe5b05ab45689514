#pragma once
// What `headon render` and `headon eval render` share: the rig opened with its renderer, and the
// frames' parameters from a parameter file or from a synthetic sequence's ground truth.
#include <filesystem>
#include <memory>
#include <vector>

#include "compute/vbr/render_params.h"
#include "compute/vbr/renderer.h"
#include "engine/io/rig_bundle.h"
#include "engine/io/sequence.h"

namespace headon::vbr {

// The number of gaze classes the rig's eye stage found (rig.json stages.eyes.classes; 0 without).
int rig_gaze_class_count(const io::RigBundle& rig);

// The parameters of every frame of `sequence` from its ground truth, related to the rig's proxy
// space by rig.json's groundtruth_rest; free gaze goes to the nearest of the rig's gaze classes
// (eyes/eyes.json). Errors: a rig without groundtruth_rest (not calibrated from synthetic input),
// a sequence without the truth params_from_groundtruth needs.
Result<std::vector<FrameParams>> rig_params_from_groundtruth(const io::RigBundle& rig, const io::Sequence& sequence,
                                                             std::vector<double>* head_residual_m = nullptr);

}  // namespace headon::vbr
