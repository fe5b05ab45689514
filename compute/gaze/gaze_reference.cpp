#include "compute/gaze/gaze_reference.h"

#include <algorithm>
#include <cmath>

namespace headon::gaze::reference {

namespace {

std::array<glm::dvec2, 6> lid_of(const shader::PupilEyeRegion& eye) {
    return {glm::dvec2(eye.lid01.x, eye.lid01.y), glm::dvec2(eye.lid01.z, eye.lid01.w),
            glm::dvec2(eye.lid23.x, eye.lid23.y), glm::dvec2(eye.lid23.z, eye.lid23.w),
            glm::dvec2(eye.lid45.x, eye.lid45.y), glm::dvec2(eye.lid45.z, eye.lid45.w)};
}

glm::dvec2 candidate(const shader::PupilEyeRegion& eye, uint32_t local) {
    return glm::dvec2(eye.grid.x, eye.grid.y) + double(eye.grid.z) * glm::dvec2(local % eye.grid_w, local / eye.grid_w);
}

double vertex_offset(double left, double centre, double right) {
    if (left < -0.5 || right < -0.5) return 0.0;
    const double curvature = left - 2.0 * centre + right;
    return curvature < 0.0 ? std::clamp(0.5 * (left - right) / curvature, -0.5, 0.5) : 0.0;
}

}  // namespace

double luma_of(uint32_t word) {
    return (0.299 * double(word & 0xFFu) + 0.587 * double((word >> 8) & 0xFFu) + 0.114 * double((word >> 16) & 0xFFu)) / 255.0;
}

bool inside_lids(const shader::PupilEyeRegion& eye, glm::dvec2 p) {
    const auto lid = lid_of(eye);
    bool inside = false;
    for (int a = 0, b = 5; a < 6; b = a++) {
        if ((lid[a].y > p.y) != (lid[b].y > p.y)) {
            const double x = lid[b].x + (p.y - lid[b].y) * (lid[a].x - lid[b].x) / (lid[a].y - lid[b].y);
            if (p.x < x) inside = !inside;
        }
    }
    return inside;
}

std::vector<double> pupil_scores(const std::vector<uint32_t>& rgba, int width, int height, const PupilRegions& regions) {
    std::vector<double> scores(regions.candidates, -1.0);
    for (const shader::PupilEyeRegion& eye : regions.eyes) {
        const double radius = eye.disc.x, outer = eye.disc.y;
        for (uint32_t local = 0; local < eye.grid_w * eye.grid_h; ++local) {
            const glm::dvec2 c = candidate(eye, local);
            if (!inside_lids(eye, c)) continue;
            const int i0 = std::max(int(std::floor(c.x - outer - 0.5)), 0), i1 = std::min(int(std::ceil(c.x + outer + 0.5)), width - 1);
            const int j0 = std::max(int(std::floor(c.y - outer - 0.5)), 0), j1 = std::min(int(std::ceil(c.y + outer + 0.5)), height - 1);
            double disc_w = 0, disc_sum = 0, ring_w = 0, ring_sum = 0;
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i) {
                    const glm::dvec2 p(i + 0.5, j + 0.5);
                    if (!inside_lids(eye, p)) continue;
                    const double d = glm::length(p - c);
                    const double w_in = std::clamp(radius + 0.5 - d, 0.0, 1.0);
                    const double w_ring = std::clamp(d - radius + 0.5, 0.0, 1.0) * std::clamp(outer + 0.5 - d, 0.0, 1.0);
                    const double y = luma_of(rgba[size_t(j) * size_t(width) + size_t(i)]);
                    disc_w += w_in, disc_sum += w_in * y;
                    ring_w += w_ring, ring_sum += w_ring * y;
                }
            if (disc_w >= eye.disc.z && ring_w >= eye.disc.w) scores[eye.first + local] = ring_sum / ring_w - disc_sum / disc_w;
        }
    }
    return scores;
}

std::array<Pupil, kEyes> select_pupils(const std::vector<double>& scores, const PupilRegions& regions) {
    std::array<Pupil, kEyes> out;
    for (int e = 0; e < kEyes; ++e) {
        const shader::PupilEyeRegion& eye = regions.eyes[e];
        const uint32_t count = eye.grid_w * eye.grid_h;
        const double* s = scores.data() + eye.first;
        double best = -2.0;
        uint32_t k = 0;
        for (uint32_t i = 0; i < count; ++i)
            if (s[i] > best) best = s[i], k = i;
        Pupil& p = out[e];
        for (uint32_t i = 0; i < count; ++i)
            if (i != k) p.runner_up = std::max(p.runner_up, s[i]);
        if (!(best > 0.0)) continue;
        const uint32_t gx = k % eye.grid_w, gy = k / eye.grid_w;
        const double ox = (gx > 0 && gx + 1 < eye.grid_w) ? vertex_offset(s[k - 1], best, s[k + 1]) : 0.0;
        const double oy = (gy > 0 && gy + 1 < eye.grid_h) ? vertex_offset(s[k - eye.grid_w], best, s[k + eye.grid_w]) : 0.0;
        p.position = glm::dvec2(eye.grid.x, eye.grid.y) + double(eye.grid.z) * glm::dvec2(gx + ox, gy + oy);
        p.score = best, p.found = true, p.index = k;
    }
    return out;
}

}  // namespace headon::gaze::reference
