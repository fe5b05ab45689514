#include "compute/synth/actor.h"

#include <algorithm>
#include <cmath>

#include "compute/raster/sh_lighting.h"
#include "compute/synth/random.h"

namespace headon::synth {

namespace {

glm::dvec3 lerp(const glm::dvec3& a, const glm::dvec3& b, double t) { return a + (b - a) * t; }

// Along a palette (piecewise linear in t ∈ [0, 1]).
glm::dvec3 palette(std::initializer_list<glm::dvec3> colours, double t) {
    const std::vector<glm::dvec3> c(colours);
    const double x = std::clamp(t, 0.0, 1.0) * double(c.size() - 1);
    const size_t i = std::min(size_t(x), c.size() - 2);
    return lerp(c[i], c[i + 1], x - double(i));
}

nlohmann::json vec(const glm::dvec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

}  // namespace

Actor make_actor(uint64_t seed, uint32_t identity_count) {
    Actor actor;
    actor.seed = seed;
    Draw id(seed, stream_identity);
    for (uint32_t i = 0; i < identity_count; ++i) actor.identity.push_back(float(actor.identity_scale * id.normal()));

    Draw look(seed, stream_appearance);
    // Skin: from fair to deep brown (measured skin albedos span roughly this range).
    const double tone_t = look.uniform();
    actor.skin.tone = palette({{0.78, 0.58, 0.48}, {0.72, 0.52, 0.40}, {0.62, 0.43, 0.32}, {0.47, 0.31, 0.22},
                               {0.30, 0.19, 0.13}},
                              tone_t);
    actor.skin.variation = look.uniform(0.03, 0.07);
    actor.skin.redness = look.uniform(0.02, 0.08);
    actor.skin.lip = actor.skin.tone * glm::dvec3(0.86, 0.58, 0.58) * look.uniform(0.85, 1.0);
    // Hair: black, browns, blond, auburn; darker skins get darker hair more often.
    const double hair_t = std::clamp(look.uniform() * (1.0 - 0.6 * tone_t), 0.0, 1.0);
    // (Kept clearly darker and more saturated than the skin: hair the skin's colour reads as baldness.)
    actor.hair.colour = palette({{0.02, 0.017, 0.015}, {0.05, 0.033, 0.022}, {0.11, 0.065, 0.035}, {0.24, 0.10, 0.04},
                                 {0.40, 0.28, 0.12}},
                                hair_t);
    actor.hair.thickness_m = look.uniform(0.02, 0.04);
    actor.hair.hairline_m = look.uniform(0.045, 0.065);
    actor.hair.sideburn_m = look.uniform(0.0, 0.02);
    actor.hair.strand_contrast = look.uniform(0.25, 0.45);
    const double iris_t = look.uniform();
    actor.eyes.iris = palette({{0.12, 0.06, 0.03}, {0.25, 0.14, 0.06}, {0.28, 0.26, 0.12}, {0.20, 0.30, 0.38},
                               {0.30, 0.42, 0.55}},
                              iris_t * iris_t * (1.0 - 0.7 * tone_t) + 0.0);
    // On the model's ~17 mm eyeball: an iris of 11–13 mm and a pupil of 4–5 mm across.
    actor.eyes.iris_radius_deg = look.uniform(19.0, 22.5);
    actor.eyes.pupil_radius_deg = look.uniform(6.5, 8.5);

    Draw body(seed, stream_body);
    actor.body.shoulder_half_width_m = body.uniform(0.19, 0.23);
    actor.body.chest_half_depth_m = body.uniform(0.10, 0.13);
    actor.body.neck_radius_m = body.uniform(0.052, 0.062);
    actor.body.neck_length_m = body.uniform(0.035, 0.055);
    const double hue = body.uniform();
    const glm::dvec3 clothing = palette({{0.08, 0.10, 0.18}, {0.45, 0.08, 0.08}, {0.10, 0.28, 0.18}, {0.55, 0.55, 0.52},
                                         {0.15, 0.25, 0.45}, {0.06, 0.06, 0.06}, {0.60, 0.45, 0.25}},
                                        hue);
    actor.body.clothing = clothing * body.uniform(0.8, 1.1);
    actor.body.clothing_accent = glm::mix(clothing, glm::dvec3(0.85), body.uniform(0.3, 0.8));
    actor.body.collar = int(body.uniform() * 3.0);
    actor.body.stripe_period_m = body.uniform() < 0.35 ? body.uniform(0.02, 0.05) : 0.0;

    Draw bg(seed, stream_background);
    actor.background.distance_m = bg.uniform(1.9, 2.4);
    actor.background.wall = palette({{0.55, 0.55, 0.52}, {0.45, 0.50, 0.55}, {0.60, 0.52, 0.42}, {0.35, 0.40, 0.35}},
                                    bg.uniform());
    actor.background.accent = actor.background.wall * bg.uniform(0.6, 0.85);
    actor.background.pattern = int(bg.uniform() * 3.0);
    actor.background.picture_u = bg.uniform() < 0.5 ? bg.uniform(0.12, 0.25) : bg.uniform(0.75, 0.88);

    // Lighting: a key light from above and to one side in front of the actor, a dimmer fill from
    // the other side, and ambient, all in the camera frame (y down, the actor looks toward −z).
    Draw light(seed, stream_lighting);
    const double side = light.uniform() < 0.5 ? -1.0 : 1.0;
    actor.key_light_direction =
        glm::normalize(glm::dvec3(side * light.uniform(0.2, 0.7), -light.uniform(0.3, 0.8), -1.0));
    const double warmth = light.uniform(-0.05, 0.08);
    const double key = light.uniform(0.55, 0.75);
    raster::add_directional_light(actor.lighting, actor.key_light_direction, key * glm::dvec3(1.0 + warmth, 1.0, 1.0 - warmth));
    raster::add_directional_light(actor.lighting, glm::dvec3(-side * 0.8, -0.1, -0.6), light.uniform(0.12, 0.25) * glm::dvec3(0.95, 1.0, 1.05));
    const double ambient = light.uniform(0.25, 0.4);
    actor.lighting[0] += glm::dvec3(ambient / 0.282095);  // irradiance `ambient` at every normal
    return actor;
}

nlohmann::json actor_json(const Actor& a) {
    nlohmann::json sh = nlohmann::json::array();
    for (const auto& c : a.lighting) sh.push_back(vec(c));
    return {
        {"seed", a.seed},
        {"identity_scale", a.identity_scale},
        {"identity", a.identity},
        {"skin", {{"tone", vec(a.skin.tone)}, {"variation", a.skin.variation}, {"redness", a.skin.redness}, {"lip", vec(a.skin.lip)}}},
        {"hair", {{"colour", vec(a.hair.colour)}, {"thickness_m", a.hair.thickness_m}, {"hairline_m", a.hair.hairline_m},
                  {"sideburn_m", a.hair.sideburn_m}, {"strand_contrast", a.hair.strand_contrast}}},
        {"eyes", {{"iris", vec(a.eyes.iris)}, {"iris_radius_deg", a.eyes.iris_radius_deg},
                  {"pupil_radius_deg", a.eyes.pupil_radius_deg}}},
        {"body", {{"shoulder_half_width_m", a.body.shoulder_half_width_m}, {"chest_half_depth_m", a.body.chest_half_depth_m},
                  {"neck_radius_m", a.body.neck_radius_m}, {"neck_length_m", a.body.neck_length_m},
                  {"clothing", vec(a.body.clothing)}, {"clothing_accent", vec(a.body.clothing_accent)},
                  {"collar", a.body.collar == 0 ? "crew" : a.body.collar == 1 ? "v-neck" : "band"},
                  {"stripe_period_m", a.body.stripe_period_m}}},
        {"background", {{"distance_m", a.background.distance_m}, {"wall", vec(a.background.wall)},
                        {"accent", vec(a.background.accent)}, {"picture_u", a.background.picture_u},
                        {"pattern", a.background.pattern == 0 ? "plain" : a.background.pattern == 1 ? "panels" : "tiles"}}},
        {"lighting", {{"model", "colour = albedo * sum_b sh[b] * Y_b(n): 9 real SH basis functions (order Y00, Y1-1, Y10, "
                                "Y11, Y2-2, Y2-1, Y20, Y21, Y22), n the camera-space unit normal (OpenCV axes), linear RGB"},
                      {"sh", sh},
                      {"key_light_direction", vec(a.key_light_direction)}}},
    };
}

}  // namespace headon::synth
