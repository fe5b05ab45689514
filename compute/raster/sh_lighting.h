#pragma once
// The lighting model of the colour target: 2nd-order real spherical harmonics, 9 RGB coefficients in
// the order of glsl/common/raster_interface.h (ShLighting). One definition of the basis and of how a
// directional light enters it, for the CPU reference, the conformance scenes and the synthetic studio.
#include <array>

#include <glm/ext/vector_double3.hpp>

namespace headon::raster {

using ShCoefficients = std::array<glm::dvec3, 9>;

// Y_0 … Y_8 at the unit direction n: 1; y, z, x; xy, yz, 3z² − 1, xz, x² − y² (with their constants).
std::array<double, 9> sh_basis(const glm::dvec3& n);

// Adds a distant light of radiance `colour` from unit-less `direction` (toward the light), convolved
// with the clamped cosine (Ramamoorthi & Hanrahan 2001: band factors π, 2π/3, π/4), so that the
// irradiance Σ c_b Y_b(n) approximates colour · max(0, n·d).
void add_directional_light(ShCoefficients& sh, glm::dvec3 direction, glm::dvec3 colour);

}  // namespace headon::raster
