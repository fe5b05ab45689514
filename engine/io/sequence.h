#pragma once
// The HeadOn sequence format (specified in docs/formats.md, "Sequence folders"):
//   DIR/sequence.json                  version, sensor, streams with intrinsics and distortion,
//                                      depth→colour extrinsics, frame list (timestamps in µs, file names)
//   DIR/color/NNNNNN.{png,jpg}         8-bit RGB
//   DIR/depth/NNNNNN.png               uint16, `unit_m` metres per unit (1 mm unless the source said otherwise)
//   DIR/depth/NNNNNN.exr               float32 metres, one channel (OpenEXR)
//   DIR/groundtruth/groundtruth.json   optional; one object per frame (camera pose, head pose, and
//                                      fields later stages add; unknown fields are kept, never refused)
// A folder is a sequence only once sequence.json exists: the writer (sequence_writer.h) writes it
// last and renames the whole folder into place, so a crash never leaves a folder that reads as valid.
//
// This header is the reader. Nothing here throws: every error names the file and, for JSON, the
// field ("'x/sequence.json': field 'frames[3].timestamp_us': ...").
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/ext/matrix_double4x4.hpp>
#include <glm/ext/vector_double3.hpp>
#include <glm/ext/vector_uint3_sized.hpp>
#include <nlohmann/json.hpp>

#include "engine/util/camera.h"
#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::io {

// The version this code writes and the newest it reads. Adding optional fields keeps the version
// (readers ignore what they do not know); a change that old readers would misread bumps it.
inline constexpr int kSequenceVersion = 1;

enum class DistortionModel {
    none,    // the images are undistorted (or the distortion is negligible)
    opencv,  // Brown–Conrady in OpenCV's order: k1 k2 p1 p2 k3
};

struct Distortion {
    DistortionModel model = DistortionModel::none;
    std::vector<double> coefficients;  // empty for none, 5 for opencv
};

// A calibrated camera: pinhole in the engine's convention (camera.h: pixel centres at +0.5 — a K
// from OpenCV, Open3D, TUM or 7-Scenes has cx, cy 0.5 smaller), width and height those of the stream.
struct CameraCalibration {
    Intrinsics pinhole;
    Distortion distortion;
};

struct ColorStream {
    int width = 0, height = 0;
    std::optional<CameraCalibration> calibration;  // nullopt: unknown (a video file, an uncalibrated camera)
};

enum class DepthEncoding {
    png_u16,  // 16-bit grey PNG, stored value × unit_m = metres, 0 = invalid
    exr_f32,  // one float32 channel in metres, 0 = invalid (unit_m is 1)
};

struct DepthStream {
    int width = 0, height = 0;
    DepthEncoding encoding = DepthEncoding::png_u16;
    double unit_m = 0.001;  // kept from the source so nothing is rescaled (TUM stores 1/5000 m)
    std::optional<CameraCalibration> calibration;
};

// Head pose in a camera's frame. A source gives what it knows: a full rigid transform, or (Biwi) a
// centre and three angles whose convention the importer records in `angles_convention`.
struct HeadPose {
    std::string camera = "depth";                // "depth" or "color": the frame the pose is in
    std::optional<glm::dmat4> head_to_camera;    // rigid, metres
    std::optional<glm::dvec3> center_m;          // head centre, metres
    std::optional<glm::dvec3> angles_deg;        // three angles as the source gives them
    std::string angles_convention;               // required with angles_deg
};

// What is known about one frame. Known fields are validated; every other field of the frame's
// object (expression, gaze, landmarks, masks, torso pose — docs/formats.md lists the reserved names)
// is kept verbatim in `extra` so a later stage can read it and the writer writes it back unchanged.
struct FrameGroundTruth {
    std::optional<glm::dmat4> camera_to_world;  // the depth camera's (colour's if no depth), rigid, metres
    std::optional<HeadPose> head_pose;
    nlohmann::json extra = nlohmann::json::object();

    bool empty() const { return !camera_to_world && !head_pose && extra.empty(); }
};

// The header of a sequence: everything in sequence.json except the frame list.
struct SequenceInfo {
    std::string sensor;                         // free text, e.g. "Microsoft Kinect v1"
    std::optional<ColorStream> color;           // at least one of color, depth
    std::optional<DepthStream> depth;
    std::optional<glm::dmat4> depth_to_color;   // rigid, metres; nullopt: unknown (unregistered cameras)
    nlohmann::json provenance = nlohmann::json::object();  // importer, source path, notes (free-form)
    // groundtruth.json's "description": what each ground-truth field means and where it came from.
    nlohmann::json groundtruth_description = nlohmann::json::object();
};

struct SequenceFrameEntry {
    int64_t timestamp_us = 0;                   // strictly increasing; the colour image's time if there is colour
    std::optional<int64_t> depth_timestamp_us;  // when depth was taken at another time (TUM association)
    std::string color_file;                     // relative to the folder ("color/000000.jpg"); empty without colour
    std::string depth_file;                     // relative ("depth/000000.png"); empty without depth
};

struct Sequence {
    std::filesystem::path dir;
    int version = kSequenceVersion;
    SequenceInfo info;
    std::vector<SequenceFrameEntry> frames;
    std::vector<FrameGroundTruth> groundtruth;  // empty (no groundtruth/), or one per frame
    std::string groundtruth_file;               // relative name of groundtruth.json; empty without ground truth
};

// The names inside a sequence folder.
inline constexpr const char* kSequenceJson = "sequence.json";
inline constexpr const char* kGroundTruthJson = "groundtruth/groundtruth.json";

struct SequenceOpenOptions {
    // Read each image file's header (a few hundred bytes: PNG IHDR, JPEG SOF, EXR header) and check
    // its size and pixel format against the stream, so a bad file is reported at open, not at frame
    // 9000. Without it, open checks only that the files exist; read_frame checks everything anyway.
    bool check_image_headers = true;
};

// True when DIR/sequence.json exists (the folder claims to be a sequence; open_sequence says if it is).
bool is_sequence_dir(const std::filesystem::path& dir);

// Reads and validates sequence.json and groundtruth.json: the schema (types, required fields,
// known enum values), the version (≤ kSequenceVersion), stream sizes and intrinsics (positive,
// finite), rigid 4×4 matrices, strictly increasing timestamps, file names (relative, inside
// color/ or depth/, extension matching the encoding, each used once), that every file exists and
// (with check_image_headers) its size and pixel format, and one ground-truth entry per frame.
Result<Sequence> open_sequence(const std::filesystem::path& dir, const SequenceOpenOptions& options = {});

struct FrameParts {
    bool color = true;
    bool depth = true;
};

struct SequenceFrame {
    Image<glm::u8vec3> color;    // RGB; empty without a colour stream or when not asked for
    Image<uint16_t> depth_raw;   // png_u16: stored units (× unit_m = metres)
    Image<float> depth_m;        // exr_f32: metres
};

// Decodes frame `index` (0-based). Errors name the file: unreadable or corrupt, a pixel format
// other than the stream's, a size other than the stream's, an index out of range.
Result<SequenceFrame> read_frame(const Sequence& sequence, size_t index, const FrameParts& parts = {});

// The ground truth of frame `index`, or an empty one when the sequence has none.
const FrameGroundTruth& frame_groundtruth(const Sequence& sequence, size_t index);

// Every frame's timestamp_us, in order.
inline std::vector<int64_t> frame_times_us(const Sequence& sequence) {
    std::vector<int64_t> times;
    for (const SequenceFrameEntry& frame : sequence.frames) times.push_back(frame.timestamp_us);
    return times;
}

}  // namespace headon::io
