#pragma once
// How dark the found pupil's disc is against the skin around the eye: the mean luma of the pixels
// inside the lid polygon within `radius` of `pupil` (the iris the search found) over the mean of
// those within `surround` × W of the polygon's bounding box but outside it. Low for an open eye
// (the studio's dark openings and a real eye's iris alike), → 1 when the lid's skin covers the eye.
// The iris disc and not the whole opening: a real eye's white sclera makes the opening as bright as
// skin when the gaze turns aside (measured on ../shared/data/video/d0.mp4).
// NaN when fewer than 4 pixels lie in the disc (the lids met) or none around.
#include "compute/gaze/pupil_regions.h"
#include "engine/util/image.h"

namespace headon::gaze {

double eye_darkness(const Image<glm::u8vec3>& colour, const shader::PupilEyeRegion& eye, glm::dvec2 pupil, double radius,
                    double width_px, double surround = 0.3);

}  // namespace headon::gaze
