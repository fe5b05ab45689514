#pragma once
// A contact sheet of a synthetic sequence (docs/synthetic.md): a few frames spread over the
// sequence, each as the sensor's colour image above its depth image (false colour, 0.4–2.5 m;
// holes black) with the ground-truth 68 landmarks (white) and pupils (red) drawn on the depth, at
// 0.4 scale (256 px wide tiles), with the frame number and time. Written by `headon synth --contact-sheet FILE.png`.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::synth {

class ContactSheet {
public:
    // Keeps `columns` frames evenly spread over `frame_count` (all of them if fewer).
    ContactSheet(uint32_t frame_count, uint32_t columns, std::string title);
    bool wants(uint32_t frame) const;
    void add(uint32_t frame, double time_s, const Image<glm::u8vec3>& colour, const Image<uint16_t>& depth_mm,
             const std::vector<glm::dvec2>& landmarks, const std::vector<glm::dvec2>& pupils);
    // PNG; errors name the file. Written atomically (temporary, then rename).
    Result<void> write(const std::filesystem::path& path) const;

private:
    struct Tile {
        uint32_t frame;
        std::vector<uint8_t> colour_bgr, depth_bgr;  // tiles, OpenCV BGR
    };
    std::vector<uint32_t> m_frames;
    std::vector<Tile> m_tiles;
    std::string m_title;
    int m_tile_w = 0, m_tile_h = 0;
};

}  // namespace headon::synth
