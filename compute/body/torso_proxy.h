#pragma once
// The source actor's torso proxy (paper §6.1.2): "we average about 20 frontal depth frames, cut the
// region below the neck and keep its largest connected component", meshed so the raster pass can
// draw it for the projective ICP of compute/body/torso_tracker.h. Its frame is the camera of the
// averaged frames (the torso at rest = identity). CPU only: it runs once per source.
//
// The neck line comes from the face (NeckLine): 68 landmarks — dlib's, the studio's truth, or the
// face tracker's model landmarks projected — give the chin (point 8) and the face's scale (the
// nose-bridge-to-chin length 27–8, which head yaw leaves unchanged); the torso starts `neck_gap`
// such lengths below the chin, past the neck and the collar, which move with the head; beside the
// neck (further than `neck_half_width` lengths from the chin's column) it starts higher, at
// `shoulder_gap`, so the proxy can keep the shoulders. Without them the torso is nearly a vertical
// extrusion (the studio's body below the shoulders is one), along which projective ICP slides
// almost freely: the main error left (docs/accuracy.md, "Torso tracking").
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

#include "compute/landmarks/face_landmarks.h"
#include "engine/io/mesh_file.h"
#include "engine/util/camera.h"
#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::body {

// Where the face ends in a depth frame's pixels (engine convention: centres at +0.5).
struct NeckLine {
    glm::dvec2 chin_px{0};  // the chin's lowest point (landmark 8)
    double scale_px = 0;    // nose bridge to chin (landmarks 27–8)
};

// Errors: a landmark that is not finite, a nose bridge at the chin (zero scale).
Result<NeckLine> neck_line_from_landmarks(const landmarks::LandmarkPoints& points);

struct TorsoProxyParams {
    int calibration_frames = 20;  // the paper's "about 20 frontal depth frames"
    // A pixel's average keeps the samples within this distance of its median: a silhouette pixel that
    // is torso in some frames and wall in others must not average to a depth in between. 2 cm is
    // ~15σ of the sensor's noise at 0.8 m, yet far below the torso-to-wall gap.
    float consistency_m = 0.02f;
    // ... and needs such samples in at least this fraction of the frames, else it stays invalid
    // (pixels valid in a few frames only are the silhouette's flicker and the sensor's dropouts).
    float min_valid_fraction = 0.5f;
    double neck_gap = 1.0;        // below the neck: this many NeckLine::scale_px below the chin
    // Beside the neck: this many below the chin. 1 (= neck_gap: no shoulders) by default because the
    // studio's skinning blends the shoulders with the neck (head weight reaches the shoulder ring),
    // so there they move with the head: with shoulders (0.4, half width 0.8) the median rotation
    // error of seeds 1–5 was 4.5 / 11.3 / 2.4 / 3.1 / 5.9°, without 3.4 / 2.4 / 3.1 / 2.6 / 4.2°.
    // A real person's shoulders are the torso's: try 0.4 there (Biwi: docs/accuracy.md).
    double shoulder_gap = 1.0;
    double neck_half_width = 0.8; // the neck's columns: this many from the chin's column either side
    // Depth gate around the face's depth (just above the chin): keeps the body (the chest is in front of the chin, the
    // shoulders up to ~20 cm behind it) and drops the room (the studio's wall is ≥ 1.2 m behind).
    float gate_front_m = 0.35f, gate_back_m = 0.35f;
    // Neighbours further apart than this are not connected, so a depth step (a chair, an arm in front,
    // the neck behind the collar) splits the foreground into components.
    float max_step_m = 0.03f;
    int min_pixels = 1500;  // smallest torso component accepted (pixels of the full-resolution frame)
    int grid_step = 2;      // mesh vertex every grid_step pixels (the ICP's finest level is full size)
};

// Per-pixel robust mean of the frames (see consistency_m, min_valid_fraction), in metres (0 = invalid).
// Errors: no frames, frames of different sizes.
Result<Image<float>> average_depth(const std::vector<Image<uint16_t>>& depth_mm, const TorsoProxyParams& params,
                                   float depth_scale = 0.001f);

struct TorsoRegion {
    Image<uint8_t> mask;  // 255 on the torso component
    int cut_row = 0;      // first row under the neck that may belong to the torso (the shoulders start higher)
    float chin_depth_m = 0;  // the face's depth just above the chin (the gate's centre)
    int pixels = 0;
};

// The torso's pixels in an averaged depth map below every one of `necks` (the averaged frames' neck
// lines: the head may nod or turn while they are recorded). Errors: no neck line, no depth around
// the chin, no component of min_pixels below the cut.
Result<TorsoRegion> torso_region(const Image<float>& depth_m, const std::vector<NeckLine>& necks, const TorsoProxyParams& params);

// The region's organised grid as triangles (two per grid cell whose corners are all on the torso and
// within max_step_m of each other, scaled by the step), camera frame, with vertex normals facing the
// camera. Errors: no triangle.
Result<io::TriangleMesh> mesh_depth_region(const Image<float>& depth_m, const Image<uint8_t>& mask, const Intrinsics& k,
                                           const TorsoProxyParams& params);

struct TorsoProxy {
    io::TriangleMesh mesh;  // the averaged frames' camera frame
    TorsoRegion region;
    Image<float> average_m;
    // With colour frames: their per-pixel mean (the proxy's texture) and each vertex's pixel as a
    // texture coordinate; empty without.
    Image<glm::u8vec4> albedo;
    std::vector<glm::vec2> uvs;
};

// The three steps above; `necks` holds each frame's neck line; `colors`, when given, one colour
// image per frame registered to depth (errors: another count or size).
Result<TorsoProxy> build_torso_proxy(const std::vector<Image<uint16_t>>& depth_mm, const std::vector<NeckLine>& necks,
                                     const Intrinsics& k, const TorsoProxyParams& params,
                                     const std::vector<Image<glm::u8vec3>>* colors = nullptr);

// The cut row of one frame's neck line under the neck (clamped to the image).
int neck_cut_row(const NeckLine& neck, const TorsoProxyParams& params, int height);
// Whether pixel (x, y) lies below the neck line's cut (under the neck or beside it at the shoulders).
bool below_neck(int x, int y, const NeckLine& neck, const TorsoProxyParams& params);

}  // namespace headon::body
