#pragma once
// Seeded test scenes for the Poisson blend, shaped like the reenactment's (paper §6.2, Fig. 8): a
// destination that looks like skin (smooth shading, a colour gradient, ±6 levels of texture), a
// source that is the same face under other lighting (a colour cast and a different gradient, so the
// blend must correct it) holding the inserted content — a dark mouth interior with a row of teeth,
// or an eye (sclera, iris, pupil) — and an elliptic region mask. Used by the conformance checks,
// the GPU tests and `headon bench --poisson`.
#include <cstdint>

#include <glm/glm.hpp>

#include "engine/util/image.h"

namespace headon::poisson {

enum class SceneRegion { mouth, eye };

struct BlendScene {
    Image<glm::u8vec3> destination, source;
    Image<float> mask;
};

struct SceneSpec {
    uint32_t width = 640, height = 480;
    SceneRegion region = SceneRegion::mouth;
    glm::dvec2 centre{320.0, 340.0};  // the region's centre (pixels)
    glm::dvec2 radii{30.0, 20.0};     // its half axes: a mouth ~60×40 px, an eye ~36×20 px
    glm::dvec2 content_shift{0.0};    // moves the inserted content (not the lighting): the next frame
    double transition = 0.0;          // mask 0.5 (not 1) over the outer part r > 1 − transition
    uint32_t seed = 1;
};

BlendScene make_blend_scene(const SceneSpec& spec);

// The eye-sized region of the same frame: left eye of a 640×480 portrait.
inline SceneSpec eye_scene_spec(uint32_t seed = 1) {
    return {.region = SceneRegion::eye, .centre = {270.0, 220.0}, .radii = {18.0, 10.0}, .seed = seed};
}

}  // namespace headon::poisson
