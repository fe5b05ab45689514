#pragma once
// How dark an eye's lid polygon is against the skin around it: the mean luma of the pixels whose
// centres lie inside the polygon over the mean of those within `surround` × W of its bounding box
// but outside it. ~0.2–0.4 for the studio's open eyes, → 1 when the lid's skin covers the eye.
// NaN when fewer than 4 pixels lie inside (the lids met) or none around.
#include "compute/gaze/pupil_regions.h"
#include "engine/util/image.h"

namespace headon::gaze {

double eye_darkness(const Image<glm::u8vec3>& colour, const shader::PupilEyeRegion& eye, double width_px, double surround = 0.3);

}  // namespace headon::gaze
