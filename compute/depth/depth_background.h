#pragma once
// Foreground by depth background subtraction: a recording of the empty scene gives each pixel's
// background depth, and a sample at or behind it (less a margin) is background and becomes invalid
// (0), so reconstruction fuses only the actor. A pixel with no background depth keeps its sample:
// nothing is known to lie behind it.
#include <filesystem>

#include "engine/util/camera.h"
#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::depth {

// The depth of the first frame of the sequence in `dir` (a sequence folder or the 7-Scenes layout),
// which must be of the camera's size. Errors name the folder.
Result<Image<uint16_t>> load_depth_background(const std::filesystem::path& dir, const Intrinsics& camera);

// Sets to 0 every sample of `depth_mm` with depth ≥ background − margin (both in whole millimetres,
// the margin rounded to the nearest). Returns how many samples were removed. Errors: images of
// different sizes, a negative or non-finite margin.
Result<size_t> remove_depth_background(Image<uint16_t>& depth_mm, const Image<uint16_t>& background_mm, double margin_m);

}  // namespace headon::depth
