#include "compute/gaze/eye_darkness.h"

#include <algorithm>
#include <cmath>

#include "compute/gaze/gaze_reference.h"
#include "engine/util/pixel_packing.h"

namespace headon::gaze {

double eye_darkness(const Image<glm::u8vec3>& colour, const shader::PupilEyeRegion& eye, glm::dvec2 pupil, double radius,
                    double width_px, double surround) {
    const glm::vec2 v[6] = {{eye.lid01.x, eye.lid01.y}, {eye.lid01.z, eye.lid01.w}, {eye.lid23.x, eye.lid23.y},
                            {eye.lid23.z, eye.lid23.w}, {eye.lid45.x, eye.lid45.y}, {eye.lid45.z, eye.lid45.w}};
    glm::dvec2 lo(INFINITY), hi(-INFINITY);
    for (const glm::vec2& p : v) lo = glm::min(lo, glm::dvec2(p)), hi = glm::max(hi, glm::dvec2(p));
    const double margin = surround * width_px;
    const int i0 = std::max(int(std::floor(lo.x - margin)), 0), i1 = std::min(int(std::ceil(hi.x + margin)), colour.width - 1);
    const int j0 = std::max(int(std::floor(lo.y - margin)), 0), j1 = std::min(int(std::ceil(hi.y + margin)), colour.height - 1);
    double inside = 0, around = 0;
    int n_inside = 0, n_around = 0;
    for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
            const double y = reference::luma_of(pack_rgba_word(colour.pixels[size_t(j) * size_t(colour.width) + size_t(i)]));
            const glm::dvec2 p(i + 0.5, j + 0.5);
            if (!reference::inside_lids(eye, p)) around += y, ++n_around;
            else if (glm::length(p - pupil) <= radius) inside += y, ++n_inside;
        }
    if (n_inside < 4 || n_around == 0 || around <= 0) return NAN;
    return (inside / n_inside) / (around / n_around);
}

}  // namespace headon::gaze
