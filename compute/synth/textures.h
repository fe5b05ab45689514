#pragma once
// The actor's procedural albedo textures (linear RGB, RGBA8), painted in each part's UV atlas
// (actor_geometry.h). A texel's colour is a function of the 3-D point it covers on the rest head,
// found by rasterising every triangle of the part in UV space (barycentric interpolation of the
// rest positions), so features are placed by the model's geometry and landmarks, not by hand-made
// UV coordinates: lips inside the outer lip contour, brows along the brow landmarks, iris and
// pupil by the angle from each eyeball's optical axis, hair where the hairline model says.
// Texels no triangle covers are filled from their neighbours (a few dilation steps) so bilinear
// filtering at UV island borders never blends in unpainted texels.
#include <array>

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

#include "compute/synth/actor.h"
#include "compute/synth/actor_geometry.h"
#include "engine/util/image.h"

namespace headon::synth {

struct ActorTextures {
    Image<glm::u8vec4> skin;        // Part::skin, also the hair shell (its UVs are the skin's)
    Image<glm::u8vec4> mouth;       // gums, tongue, teeth
    std::array<Image<glm::u8vec4>, 2> eyes;  // [left, right] eyeball shells, each from its own rig
    Image<glm::u8vec4> lashes;
    Image<glm::u8vec4> body;        // skin of the lower neck, the clothing
    Image<glm::u8vec4> background;
};

// `scale` shrinks every texture (1 = full size: skin 2048×1024); tests may use less.
ActorTextures paint_textures(const Actor& actor, const ActorGeometry& geometry, const PosedFace& face, int scale_down = 1);

}  // namespace headon::synth
