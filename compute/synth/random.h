#pragma once
// Deterministic randomness for the synthetic actor studio. Everything random in a sequence —
// the actor, its animation, the sensor noise of every pixel — is a pure function of (seed, stream,
// index): a counter-based hash (SplitMix64's finaliser) rather than a stateful engine, so a value
// does not depend on how many were drawn before it, on threads, or on the standard library
// (std::normal_distribution's output differs between implementations; this does not).
#include <cmath>
#include <cstdint>

namespace headon::synth {

inline uint64_t mix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

inline uint64_t hash(uint64_t a, uint64_t b) { return mix64(a ^ mix64(b)); }
inline uint64_t hash(uint64_t a, uint64_t b, uint64_t c) { return hash(hash(a, b), c); }
inline uint64_t hash(uint64_t a, uint64_t b, uint64_t c, uint64_t d) { return hash(hash(a, b, c), d); }

// Uniform in [0, 1) with 53 bits.
inline double to_unit(uint64_t h) { return double(h >> 11) * 0x1.0p-53; }

// Standard normal by Box–Muller from two hashes of the same key.
inline double to_normal(uint64_t h) {
    const double u1 = 1.0 - to_unit(mix64(h)), u2 = to_unit(mix64(h ^ 0x5bd1e995ull));
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// A sequential draw of values keyed by (seed, stream): the i-th call returns value i.
class Draw {
public:
    Draw(uint64_t seed, uint64_t stream) : m_key(hash(seed, stream)) {}
    double uniform() { return to_unit(hash(m_key, m_count++)); }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    double normal() { return to_normal(hash(m_key, m_count++)); }
    double normal(double mean, double sigma) { return mean + sigma * normal(); }

private:
    uint64_t m_key;
    uint64_t m_count = 0;
};

// Streams: one per use, so adding draws to one never changes another.
enum Stream : uint64_t {
    stream_identity = 1,
    stream_appearance,
    stream_texture,
    stream_body,
    stream_lighting,
    stream_background,
    stream_animation,
    stream_depth_noise,
    stream_colour_noise,
};

}  // namespace headon::synth
