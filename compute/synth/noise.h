#pragma once
// Smooth value noise for the procedural textures: trilinear interpolation (smoothstep-weighted) of
// hashed lattice values, summed over octaves. Deterministic from the seed (random.h).
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

#include "compute/synth/random.h"

namespace headon::synth {

// In [−1, 1], lattice spacing 1.
inline double value_noise(uint64_t seed, const glm::dvec3& p) {
    const glm::dvec3 f = glm::floor(p), t = p - f;
    const glm::dvec3 w = t * t * (3.0 - 2.0 * t);
    const int64_t x = int64_t(f.x), y = int64_t(f.y), z = int64_t(f.z);
    auto v = [&](int64_t dx, int64_t dy, int64_t dz) {
        return 2.0 * to_unit(hash(seed, uint64_t(x + dx), uint64_t(y + dy), uint64_t(z + dz))) - 1.0;
    };
    const double x00 = glm::mix(v(0, 0, 0), v(1, 0, 0), w.x), x10 = glm::mix(v(0, 1, 0), v(1, 1, 0), w.x);
    const double x01 = glm::mix(v(0, 0, 1), v(1, 0, 1), w.x), x11 = glm::mix(v(0, 1, 1), v(1, 1, 1), w.x);
    return glm::mix(glm::mix(x00, x10, w.y), glm::mix(x01, x11, w.y), w.z);
}

// Octaves of value_noise, each twice the frequency and half the amplitude; about [−1, 1].
inline double fractal_noise(uint64_t seed, const glm::dvec3& p, int octaves) {
    double sum = 0, amplitude = 1, norm = 0;
    glm::dvec3 q = p;
    for (int o = 0; o < octaves; ++o) {
        sum += amplitude * value_noise(seed + uint64_t(o) * 7919u, q);
        norm += amplitude;
        amplitude *= 0.5;
        q *= 2.03;
    }
    return sum / norm;
}

}  // namespace headon::synth
