#pragma once
// `headon calibrate` as one library call (issue 9 item 9): the body-calibration recording, the
// eye-calibration recording and the empty scene turned into a rig bundle (engine/io/rig_bundle.h).
// Stages, in order, each timed:
//   fusion        the proxy fused from the body recording (compute/tsdf/fuse_sequence.h)
//   eyes          eye-calibration poses, gaze classes and class textures (compute/eyes); early,
//                 because it is what finds an eye recording of another person
//   landmarks     the frontal frame's 68 landmarks, lifted onto the proxy (compute/facefit)
//   face_fit      the face model fitted to the proxy on the GPU (compute/facefit)
//   transfer      the 53 expression blendshapes carried onto the proxy (compute/transfer)
//   skeleton      torso, neck and head joints from the fit and the proxy's sections (compute/body)
//   skinning      skin weights and body-part masks (compute/body)
//   refinement    every body frame re-tracked, head and torso apart (part_refinement.h)
//   segmentation  space-time GrabCut alpha per body frame (compute/segmentation)
//   write         the bundle, atomically
// Every input is opened and checked before the first stage, so a missing background or an eye
// recording of another camera fails in a second, not after minutes; nothing is written unless all
// stages succeed.
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "compute/body/skeleton.h"
#include "compute/body/skin_weights.h"
#include "compute/eyes/eye_calibration.h"
#include "compute/face/blendshape_passes.h"
#include "compute/facefit/facefit_params.h"
#include "compute/rig/part_refinement.h"
#include "compute/segmentation/segmentation_params.h"
#include "compute/transfer/transfer_params.h"
#include "compute/tsdf/fuse_sequence.h"

namespace headon::rig {

struct CalibrationInput {
    std::filesystem::path body, eyes, background;
    // Evaluate every stage against the synthetic studio's ground truth (docs/accuracy.md, "Rig").
    bool groundtruth = false;
};

struct CalibrationParams {
    tsdf::FusionParams fusion;
    int landmark_stride = 5;  // body frames between frontal-frame candidates
    facefit::FaceFitParams fit;
    transfer::TransferParams transfer;
    body::SkeletonParams skeleton;
    body::SkinningParams skinning;
    PartRefinementParams refinement;
    segmentation::SegmentationParams segmentation;
    eyes::EyeCalibrationParams eyes;
};

// (stage, done, total): per frame or per step inside a stage; total 0 for a stage without steps.
using CalibrationProgress = std::function<void(const std::string& stage, size_t done, size_t total)>;

// Writes the rig bundle to `out` and returns the report: per-stage summaries, "seconds" per stage
// and, with groundtruth, the figures of issue 9 item 10. Errors name the file or the reason; `out`
// is then as it was.
Result<nlohmann::json> calibrate_rig(gpu::Context& context, const face::FaceModel& model, face::FaceModelGpu& model_gpu,
                                     landmarks::LandmarkDetector& detector, const CalibrationInput& input,
                                     const std::filesystem::path& out, const CalibrationParams& params = {},
                                     const CalibrationProgress& progress = {});

}  // namespace headon::rig
