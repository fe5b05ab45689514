#pragma once
// Host images → the 32-bit words GPU passes read (glsl/common/depth_interface.h): depth as two
// uint16 pixels per word, padded to a whole word; colour as one RGBA8 word per pixel, alpha 255.
// One definition for every producer (the depth stage's uploads, the capture upload pass), so the
// layouts cannot drift apart. `words` is reused, so a caller that keeps it allocates once.
#include <cstdint>
#include <cstring>
#include <vector>

#include <glm/glm.hpp>

#include "engine/util/image.h"

namespace headon {

inline void pack_depth_words(const Image<uint16_t>& depth, std::vector<uint32_t>& words) {
    words.assign((depth.pixels.size() + 1) / 2, 0);
    std::memcpy(words.data(), depth.pixels.data(), depth.pixels.size() * sizeof(uint16_t));
}

inline void pack_rgba_words(const Image<glm::u8vec3>& rgb, std::vector<uint32_t>& words) {
    words.resize(rgb.pixels.size());
    for (size_t i = 0; i < words.size(); ++i) {
        const glm::u8vec3& c = rgb.pixels[i];
        words[i] = uint32_t(c.r) | uint32_t(c.g) << 8 | uint32_t(c.b) << 16 | 0xFF000000u;
    }
}

}  // namespace headon
