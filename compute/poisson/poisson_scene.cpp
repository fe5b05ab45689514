#include "compute/poisson/poisson_scene.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace headon::poisson {

namespace {

glm::u8vec3 to_levels(glm::dvec3 c) {
    return glm::u8vec3(glm::clamp(glm::round(c), glm::dvec3(0.0), glm::dvec3(255.0)));
}

// The inserted content at p relative to the region's centre, normalised by its radii (r = 1 on the
// ellipse); outside the content (r > 1.15) the source shows its own skin.
glm::dvec3 content(SceneRegion region, glm::dvec2 q, glm::dvec3 skin) {
    const double r = glm::length(q);
    if (r > 1.15) return skin;
    if (region == SceneRegion::mouth) {
        const double lip = std::clamp((1.15 - r) / 0.3, 0.0, 1.0);       // lips: redder, darker skin
        const glm::dvec3 lips = glm::mix(skin, glm::dvec3(150, 60, 70), 0.7);
        if (r > 0.85) return glm::mix(skin, lips, lip);
        const bool teeth = q.y > -0.7 && q.y < -0.2 && std::fmod(std::abs(q.x * 6.0) + 10.0, 1.0) > 0.12;
        return teeth ? glm::dvec3(230, 225, 205) : glm::dvec3(45, 15, 20);  // teeth over a dark cavity
    }
    if (r > 0.95) return glm::mix(skin, glm::dvec3(90, 60, 50), 0.6);    // lid line
    const double iris = glm::length(q * glm::dvec2(1.0, 1.8));
    if (iris < 0.18) return glm::dvec3(15, 10, 10);                       // pupil
    if (iris < 0.45) return glm::dvec3(70, 95, 60);                       // iris
    return glm::dvec3(225, 220, 215);                                     // sclera
}

}  // namespace

BlendScene make_blend_scene(const SceneSpec& s) {
    BlendScene scene;
    const int w = int(s.width), h = int(s.height);
    scene.destination = Image<glm::u8vec3>(w, h);
    scene.source = Image<glm::u8vec3>(w, h);
    scene.mask = Image<float>(w, h, 0.0f);
    std::mt19937 rng(s.seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const glm::dvec3 base(190 + 10 * unit(rng), 140 + 10 * unit(rng), 115 + 10 * unit(rng));
    const glm::dvec3 cast(-35 + 8 * unit(rng), -25 + 8 * unit(rng), -5 + 8 * unit(rng));  // other lighting
    const glm::dvec2 light(unit(rng), unit(rng));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::dvec2 p(x + 0.5, y + 0.5), uv = p / glm::dvec2(w, h);
            const double texture = 6.0 * unit(rng);  // per-pixel skin texture, shared by both images
            const double shade = 0.85 + 0.15 * std::sin(3.0 * uv.x + 1.0) * std::cos(2.0 * uv.y);
            const glm::dvec3 skin = base * shade + glm::dvec3(texture);
            scene.destination.at(x, y) = to_levels(skin + 20.0 * (uv.x - 0.5) * glm::dvec3(1.0, 0.8, 0.6));
            const glm::dvec3 lit = skin * (1.0 + 0.1 * glm::dot(uv - 0.5, light)) + cast;
            const glm::dvec2 q = (p - s.centre - s.content_shift) / s.radii;
            scene.source.at(x, y) = to_levels(content(s.region, q, lit));
            const double r = glm::length((p - s.centre) / s.radii);
            if (r <= 1.0) scene.mask.at(x, y) = r > 1.0 - s.transition ? 0.5f : 1.0f;
        }
    return scene;
}

}  // namespace headon::poisson
