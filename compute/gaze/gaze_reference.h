#pragma once
// Double-precision CPU reference of the pupil search (glsl/gaze/pupil_score.comp and
// pupil_select.comp): the same candidates (pupil_regions.h), the same score, the same choice
// (highest score, ties to the lower index) and the same parabola refinement.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/ext/vector_double2.hpp>

#include "compute/gaze/pupil_regions.h"

namespace headon::gaze::reference {

// BT.601 luma of an RGBA8 word, 0..1.
double luma_of(uint32_t word);
bool inside_lids(const shader::PupilEyeRegion& eye, glm::dvec2 p);

// Score of every candidate, both eyes (index = region.first + gy · grid_w + gx); −1 where invalid.
std::vector<double> pupil_scores(const std::vector<uint32_t>& rgba, int width, int height, const PupilRegions& regions);

struct Pupil {
    glm::dvec2 position{0};
    double score = 0;
    bool found = false;
    uint32_t index = 0;     // the chosen candidate (within its eye's grid)
    double runner_up = -2;  // the best score of any other candidate (how close the choice was)
};
std::array<Pupil, kEyes> select_pupils(const std::vector<double>& scores, const PupilRegions& regions);

}  // namespace headon::gaze::reference
