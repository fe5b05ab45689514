#include "compute/synth/sensor.h"

#include <algorithm>
#include <cmath>

#include "compute/synth/random.h"

namespace headon::synth {

std::optional<SensorModel> sensor_preset(const std::string& name) {
    SensorModel s;
    s.name = name;
    if (name == "xtion") {
        s.description = "synthetic Asus Xtion Pro Live (HeadOn synth studio)";
        s.intrinsics = {570.3, 570.3, 320.0, 240.0, 640, 480};
        s.min_m = 0.45;
        s.max_m = 3.5;
    } else if (name == "kinect") {
        s.description = "synthetic Microsoft Kinect v1 (HeadOn synth studio)";
        s.intrinsics = {525.0, 525.0, 320.0, 240.0, 640, 480};
        s.min_m = 0.5;
        s.max_m = 4.0;
    } else {
        return std::nullopt;
    }
    return s;
}

nlohmann::json sensor_json(const SensorModel& s) {
    const Intrinsics& k = s.intrinsics;
    return {{"name", s.name},
            {"intrinsics", {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"width", k.width}, {"height", k.height},
                            {"convention", "pixel centres at +0.5; depth and colour registered (one camera)"}}},
            {"depth_model", "disparity d = fx*b/z + N(0, sigma_d), quantised to steps of step_px, z = fx*b/d, rounded to mm"},
            {"baseline_m", s.baseline_m},
            {"disparity_sigma_px", s.disparity_sigma_px},
            {"disparity_step_px", s.disparity_step_px},
            {"range_m", {s.min_m, s.max_m}},
            {"grazing_cos", s.grazing_cos},
            {"grazing_ramp", s.grazing_ramp},
            {"edge_dropout", s.edge_dropout},
            {"colour_read_sigma", s.colour_read_sigma},
            {"colour_shot", s.colour_shot}};
}

Image<uint16_t> sense_depth(const SensorModel& s, const Image<float>& depth, const Image<glm::vec4>& normals,
                            uint64_t frame_key) {
    const int w = depth.width, h = depth.height;
    const Intrinsics& k = s.intrinsics;
    const double fb = k.fx * s.baseline_m;
    Image<uint16_t> out(w, h, 0);
    const uint64_t key = hash(frame_key, stream_depth_noise);
    for (int y = 0; y < h; ++y) {
        // Projector shadow: the projector sits b to the right, so a point at x is lit only if no
        // surface right of it maps to a smaller projector column x − d.
        double min_projector = 1e30;
        std::vector<uint8_t> shadow(size_t(w), 0);
        for (int x = w - 1; x >= 0; --x) {
            const double z = depth.at(x, y);
            if (z <= 0) continue;
            const double xp = x + 0.5 - fb / z;
            if (xp > min_projector + 0.5) shadow[size_t(x)] = 1;
            min_projector = std::min(min_projector, xp);
        }
        for (int x = 0; x < w; ++x) {
            const double z = depth.at(x, y);
            if (z <= 0 || z < s.min_m || z > s.max_m || shadow[size_t(x)]) continue;
            const uint64_t px = hash(key, uint64_t(y) * uint64_t(w) + uint64_t(x));
            // A depth discontinuity next to the pixel: a random fringe of holes.
            bool edge = false;
            for (int d = 0; d < 4; ++d) {
                const int nx = x + (d == 0) - (d == 1), ny = y + (d == 2) - (d == 3);
                if (!depth.contains(nx, ny)) continue;
                const double nz = depth.at(nx, ny);
                edge = edge || nz <= 0 || std::abs(nz - z) > 0.02;
            }
            if (edge && to_unit(hash(px, 1)) < s.edge_dropout) continue;
            // Grazing angles.
            const glm::dvec3 n(normals.at(x, y));
            const glm::dvec3 ray = glm::normalize(glm::dvec3((x + 0.5 - k.cx) / k.fx, (y + 0.5 - k.cy) / k.fy, 1.0));
            const double c = std::abs(glm::dot(n, ray));
            if (c < s.grazing_cos) continue;
            if (c < s.grazing_cos + s.grazing_ramp && to_unit(hash(px, 2)) < 1.0 - (c - s.grazing_cos) / s.grazing_ramp) continue;
            // Disparity noise and quantisation.
            const double d = fb / z + s.disparity_sigma_px * to_normal(hash(px, 3));
            const double dq = std::round(d / s.disparity_step_px) * s.disparity_step_px;
            if (dq <= 0) continue;
            const double mm = std::round(fb / dq * 1000.0);
            out.at(x, y) = uint16_t(std::clamp(mm, 0.0, 65535.0));
        }
    }
    return out;
}

Image<glm::u8vec3> sense_colour(const SensorModel& s, const std::vector<uint32_t>& rgba, int w, int h, uint64_t frame_key) {
    Image<glm::u8vec3> out(w, h);
    const uint64_t key = hash(frame_key, stream_colour_noise);
    for (size_t i = 0; i < out.pixels.size(); ++i) {
        const uint32_t c = rgba[i];
        glm::u8vec3 o;
        for (int ch = 0; ch < 3; ++ch) {
            const double v = double((c >> (8 * ch)) & 0xff) / 255.0;
            const double sigma = std::sqrt(s.colour_read_sigma * s.colour_read_sigma + s.colour_shot * v);
            const double noisy = v + sigma * to_normal(hash(key, i, uint64_t(ch)));
            o[ch] = uint8_t(std::clamp(std::lround(noisy * 255.0), 0l, 255l));
        }
        out.pixels[i] = o;
    }
    return out;
}

}  // namespace headon::synth
