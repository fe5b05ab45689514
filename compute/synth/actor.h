#pragma once
// A synthetic actor (issue 4 item 4): everything about a person that a seed decides. The
// parameters are drawn here; the geometry and textures they imply are built by actor_geometry.h,
// so actor.json (actor_json) can state what was drawn without any mesh.
//
// Identity: the ICT model's 100 identity coefficients ~ N(0, 1), scaled by `identity_scale` (0.8:
// the model's ±3σ extremes look caricatured, and the tracker's regulariser assumes N(0, 1)).
// Colours are linear RGB in [0, 1] as the albedo textures store them (the raster pass multiplies
// albedo by SH irradiance, no gamma: the paper's image-formation model).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

namespace headon::synth {

struct SkinParams {
    glm::dvec3 tone;        // base albedo
    double variation = 0;   // relative amplitude of low-frequency blotches
    double redness = 0;     // cheeks, nose, ears
    glm::dvec3 lip;         // lip albedo
};

struct HairParams {
    glm::dvec3 colour;
    double thickness_m = 0;    // shell offset at the crown
    double hairline_m = 0;     // front hairline height above the brows' landmarks (model −y)
    double sideburn_m = 0;     // how far down the sides the hair reaches, relative to the ear top
    double strand_contrast = 0;
};

struct EyeParams {
    glm::dvec3 iris;
    double iris_radius_deg = 0;   // angular radius on the eyeball, about its axis
    double pupil_radius_deg = 0;
};

struct BodyParams {
    double shoulder_half_width_m = 0;  // at the shoulders (arms included)
    double chest_half_depth_m = 0;
    double neck_radius_m = 0;
    double neck_length_m = 0;          // from the ICT mesh's neck boundary to the neck base
    glm::dvec3 clothing;               // main clothing albedo
    glm::dvec3 clothing_accent;        // stripes / collar trim
    int collar = 0;                    // 0: crew neck, 1: V-neck, 2: shirt collar band
    double stripe_period_m = 0;        // 0: plain
};

struct BackgroundParams {
    double distance_m = 0;             // camera to the wall plane
    glm::dvec3 wall, accent;           // two paint colours
    int pattern = 0;                   // 0: plain with a gradient, 1: vertical panels, 2: tiles
    double picture_u = 0;              // a framed picture's centre across the wall (0…1)
};

struct Actor {
    uint64_t seed = 0;
    double identity_scale = 0.8;
    std::vector<float> identity;       // model.identity_count coefficients
    SkinParams skin;
    HairParams hair;
    EyeParams eyes;
    BodyParams body;
    BackgroundParams background;
    std::array<glm::dvec3, 9> lighting{};  // SH irradiance coefficients (raster_interface.h ShLighting), camera frame
    glm::dvec3 key_light_direction{};      // unit, towards the light, camera frame (how `lighting` was made)
};

// Draws the actor for `seed` (any 64-bit value). identity_count: the face model's.
Actor make_actor(uint64_t seed, uint32_t identity_count);

nlohmann::json actor_json(const Actor& actor);

}  // namespace headon::synth
