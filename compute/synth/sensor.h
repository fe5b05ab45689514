#pragma once
// The simulated RGB-D sensor: intrinsics (registered depth and colour: one camera) and the noise a
// structured-light sensor adds, all from the seed (random.h), per pixel and frame:
//
// depth  disparity d = f·b / z (pixels); Gaussian noise of σ_d on d, then quantised to steps of
//        1/8 px, as the sensor's stereo matcher does — so the depth noise σ_z = z²·σ_d / (f·b) grows
//        with distance² and so does the quantisation step (Khoshelham & Elberink 2012); then
//        millimetres (uint16).
//        Holes: the projector's shadow (points the projector, b to the camera's right, cannot
//        see), a random fringe at depth discontinuities (silhouettes), grazing surfaces
//        (|n·ray| below a threshold, with a random ramp above it), and outside [min, max] range.
// colour Gaussian read noise plus shot noise (σ² = σ_read² + k·I), clamped and rounded to 8 bits.
#include <cstdint>
#include <optional>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>
#include <nlohmann/json.hpp>

#include "engine/util/camera.h"
#include "engine/util/image.h"

namespace headon::synth {

struct SensorModel {
    std::string name;            // "xtion", "kinect"
    std::string description;     // for sequence.json's `sensor`
    Intrinsics intrinsics;       // engine convention (pixel centres at +0.5), depth = colour
    double baseline_m = 0.075;   // projector to IR camera
    double disparity_sigma_px = 0.08;
    double disparity_step_px = 0.125;
    double min_m = 0.45, max_m = 3.5;
    double grazing_cos = 0.17;   // |n·ray| below: no depth (≈ 80°)
    double grazing_ramp = 0.12;  // … and a dropout probability falling to 0 over this much more
    double edge_dropout = 0.5;   // probability that a pixel next to a depth discontinuity (> 2 cm) is a hole
    double colour_read_sigma = 1.5 / 255.0;
    double colour_shot = 0.00015;  // shot-noise variance per unit intensity

    // The depth standard deviation at z before quantisation.
    double depth_sigma_m(double z) const { return z * z * disparity_sigma_px / (intrinsics.fx * baseline_m); }
    // The quantisation step at z (the depth change of one disparity step).
    double depth_step_m(double z) const { return z * z * disparity_step_px / (intrinsics.fx * baseline_m); }
};

// "xtion" (Asus Xtion Pro Live, 640×480, fx = fy = 570.3) or "kinect" (Microsoft Kinect v1,
// fx = fy = 525); nullopt for other names.
std::optional<SensorModel> sensor_preset(const std::string& name);

nlohmann::json sensor_json(const SensorModel& sensor);

// Ideal depth (metres, 0 = nothing) and camera-space normals (xyz; 0 = nothing) → sensor depth in
// millimetres. `frame_key`: hash of the seed and the frame index.
Image<uint16_t> sense_depth(const SensorModel& sensor, const Image<float>& depth_m, const Image<glm::vec4>& normals,
                            uint64_t frame_key);
// Ideal colour (RGBA8 from the raster pass, R in the low byte) → sensor colour.
Image<glm::u8vec3> sense_colour(const SensorModel& sensor, const std::vector<uint32_t>& rgba, int width, int height,
                                uint64_t frame_key);

}  // namespace headon::synth
