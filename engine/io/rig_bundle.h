#pragma once
// The rig bundle (design §5, docs/formats.md "Rig bundle"): what `headon calibrate` writes and every
// later stage (rendering, reenactment) reads.
//
//   RIGDIR/rig.json                 format, version, cameras, provenance, per-stage summaries (last)
//   RIGDIR/rig.glb                  the proxy, its skin, 53 morph targets and vertex masks (rig_glb.h)
//   RIGDIR/keyframes/keyframes.json per calibration frame: its files and the three parts' poses
//   RIGDIR/keyframes/NNNNNN.png|jpg the frame's colour, copied byte for byte from the recording
//   RIGDIR/keyframes/NNNNNN_alpha.png  its foreground alpha (8-bit)
//   RIGDIR/eyes/                    the eye classes (compute/eyes: class_NN.png, eyes.json)
//   RIGDIR/background.png           the background plate (colour of the empty scene, RGB), which
//                                   rendering composites the actor over
//
// Written atomically (atomic_folder.h): RIGDIR appears complete or not at all; only a rig folder
// (one with rig.json) or an empty folder is ever replaced.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <glm/ext/matrix_double4x4.hpp>
#include <nlohmann/json.hpp>

#include "engine/io/rig_glb.h"
#include "engine/util/camera.h"
#include "engine/util/image.h"

namespace headon::io {

// 2: the background plate (version 1 had none, so it cannot be rendered).
inline constexpr int k_rig_bundle_version = 2;

struct RigKeyframe {
    size_t frame = 0;  // index in the body-calibration recording
    int64_t timestamp_us = 0;
    std::filesystem::path color;  // writing: the recording's colour file; reading: the copy in keyframes/
    std::filesystem::path alpha;  // reading: keyframes/NNNNNN_alpha.png
    // Per part (torso, neck, head, in JointId order): the rigid motion taking the part's rest
    // geometry (proxy space) into this frame's colour camera.
    std::array<glm::dmat4, joint_count> camera_from_part{glm::dmat4(1.0), glm::dmat4(1.0), glm::dmat4(1.0)};
};

struct RigBundleWrite {
    RigMesh mesh;
    std::vector<RigKeyframe> keyframes;
    std::vector<const Image<uint8_t>*> alphas;  // one per keyframe
    const Image<glm::u8vec3>* background = nullptr;  // required, the colour camera's size
    nlohmann::json info;  // merged into rig.json: cameras, provenance, stage summaries
    // Writes the eye folder into the given (not yet existing) path.
    std::function<Result<void>(const std::filesystem::path& eyes_dir)> write_eyes;
};

// (files done, files in all) while keyframes are written.
using RigWriteProgress = std::function<void(size_t done, size_t total)>;

// Errors name the file; on any error RIGDIR is as it was and no partial folder is left.
Result<void> write_rig_bundle(const std::filesystem::path& dir, const RigBundleWrite& bundle, const RigWriteProgress& progress = {});

struct RigBundle {
    std::filesystem::path dir;
    nlohmann::json info;  // rig.json
    Intrinsics colour, depth;  // rig.json color_camera, depth_camera
    glm::dmat4 depth_to_colour{1.0};
    RigMesh mesh;
    std::vector<RigKeyframe> keyframes;
    std::filesystem::path eyes_dir;
    std::filesystem::path background;  // background.png
};

// Reads rig.json, rig.glb and keyframes.json and checks that every file they name exists. Errors
// name the file: not a rig folder, another version, a missing or malformed file.
Result<RigBundle> open_rig_bundle(const std::filesystem::path& dir);

}  // namespace headon::io
