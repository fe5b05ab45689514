#include "compute/gaze/pupil_regions.h"

#include <algorithm>
#include <cmath>

namespace headon::gaze {

EyeLandmarks eye_landmarks(int eye) {
    // iBUG 36–41: 36 outer, 37 38 upper, 39 inner, 40 41 lower; 42–47: 42 inner, 43 44 upper, 45 outer, 46 47 lower.
    return eye == 0 ? EyeLandmarks{45, 44, 43, 42, 47, 46} : EyeLandmarks{36, 37, 38, 39, 40, 41};
}

PupilRegions make_pupil_regions(const landmarks::LandmarkPoints& points, const GazeParams& params) {
    PupilRegions out;
    uint32_t first = 0;
    for (int e = 0; e < kEyes; ++e) {
        const EyeLandmarks l = eye_landmarks(e);
        const int order[6] = {l.outer, l.upper0, l.upper1, l.inner, l.lower0, l.lower1};
        glm::dvec2 lo(INFINITY), hi(-INFINITY);
        glm::vec2 v[6];
        for (int i = 0; i < 6; ++i) {
            v[i] = glm::vec2(points[order[i]]);
            lo = glm::min(lo, points[order[i]]), hi = glm::max(hi, points[order[i]]);
        }
        shader::PupilEyeRegion& r = out.eyes[e];
        r.lid01 = {v[0], v[1]}, r.lid23 = {v[2], v[3]}, r.lid45 = {v[4], v[5]};
        const double width = glm::length(points[l.outer] - points[l.inner]);
        const glm::dvec2 extent = glm::max(hi - lo, glm::dvec2(0.0));
        const double cap = double(std::max(params.max_grid, 2) - 1);
        const double step = std::max({params.step_px, extent.x / cap, extent.y / cap});
        r.grid = glm::vec4(glm::vec2(lo), float(step), 0.0f);
        r.grid_w = uint32_t(std::floor(extent.x / step)) + 1;
        r.grid_h = uint32_t(std::floor(extent.y / step)) + 1;
        const double radius = std::max(params.iris_radius * width, 0.5);
        const double outer = params.ring_outer * radius;
        r.disc = glm::vec4(float(radius), float(outer), float(params.min_disc_visible * M_PI * radius * radius),
                           float(params.min_ring_visible * M_PI * (outer * outer - radius * radius)));
        r.first = first;
        first += r.grid_w * r.grid_h;
    }
    out.candidates = first;
    return out;
}

}  // namespace headon::gaze
