#pragma once
// One eye texture per gaze class: the per-pixel median of that class's head-aligned crops
// (eye_crop.h), so a frame's noise, a late saccade or a half blink does not show; and the folder
// the textures are written to (PNG per class + eyes.json), atomically.
#include <filesystem>
#include <vector>

#include <glm/ext/vector_float3.hpp>
#include <glm/ext/vector_uint3_sized.hpp>
#include <nlohmann/json.hpp>

#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::eyes {

// Per pixel and channel, the median over the crops (all the same size; none: an empty image).
Image<glm::vec3> median_texture(const std::vector<const Image<glm::vec3>*>& crops);

// Linear 0…1 → 8 bits, rounded and clamped.
Image<glm::u8vec3> to_rgb8(const Image<glm::vec3>& image);

// Textures side by side, `columns` to a row, a 2-pixel dark gap between them, each scaled up by
// `scale` (nearest): the picture a person opens. Textures of another size than the first are skipped.
Image<glm::u8vec3> texture_sheet(const std::vector<const Image<glm::u8vec3>*>& textures, int columns, int scale);

struct NamedTexture {
    std::string file;  // e.g. "class_03.png"
    const Image<glm::u8vec3>* image = nullptr;
};

// Writes the textures and `index` (as eyes.json, last) into a hidden sibling folder, then renames
// it to `dir`. An existing `dir` is replaced only when it is an eye folder (holds eyes.json) or
// empty; anything else is refused and left alone. Errors name the path.
Result<void> write_eye_folder(const std::filesystem::path& dir, const std::vector<NamedTexture>& textures,
                              const nlohmann::json& index);

}  // namespace headon::eyes
