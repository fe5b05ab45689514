#pragma once
// Host images → the 32-bit words GPU passes read (glsl/common/depth_interface.h): depth as two
// uint16 pixels per word, padded to a whole word; colour as one RGBA8 word per pixel, alpha 255.
// One definition for every producer (the depth stage's uploads, the capture upload pass), so the
// layouts cannot drift apart. `words` is reused, so a caller that keeps it allocates once.
// unpack_rgb reads such a word back (alpha ignored): readbacks of colour targets and TSDF colours.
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

inline uint32_t pack_rgba_word(glm::u8vec3 c) {
    return uint32_t(c.r) | uint32_t(c.g) << 8 | uint32_t(c.b) << 16 | 0xFF000000u;
}

inline void pack_rgba_words(const Image<glm::u8vec3>& rgb, std::vector<uint32_t>& words) {
    words.resize(rgb.pixels.size());
    for (size_t i = 0; i < words.size(); ++i) words[i] = pack_rgba_word(rgb.pixels[i]);
}

inline glm::u8vec3 unpack_rgb(uint32_t word) {
    return glm::u8vec3(word & 0xFFu, (word >> 8) & 0xFFu, (word >> 16) & 0xFFu);
}

// The same as 0…1 doubles, as references and error metrics compare them.
inline glm::dvec3 unpack_rgb_unit(uint32_t word) { return glm::dvec3(unpack_rgb(word)) / 255.0; }

}  // namespace headon
