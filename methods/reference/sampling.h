// Random numbers and sampling routines of the path tracer. The generator is counter-based:
// every (pixel, sample, seed) triple hashes to its own PCG32 stream, so an image does not
// depend on the thread count or tile order, and batches with different seeds are
// independent.
#pragma once
#include <cmath>
#include <cstdint>

#include "pipeline/core/math.h"

namespace strandlab {

constexpr float kPi = 3.14159265358979323846f;

// SplitMix64's finalizer (Steele et al. 2014) as a 64-bit hash: mixes the key triple into
// the state and the stream of a PCG32 generator.
inline uint64_t splitmix64(uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// PCG32 (O'Neill 2014): 64-bit LCG state, XSH-RR output.
class Rng {
public:
    // One stream per (pixel, sample, seed): both state and increment come from the hash,
    // so streams of different keys are distinct sequences, not shifted copies.
    Rng(uint64_t pixel, uint64_t sample, uint64_t seed) {
        uint64_t key = splitmix64(seed ^ splitmix64(pixel ^ splitmix64(sample)));
        inc_ = (splitmix64(key ^ 0x5851f42d4c957f2dull) << 1u) | 1u;
        state_ = key + inc_;
        next();
    }
    uint32_t next() {
        uint64_t old = state_;
        state_ = old * 6364136223846793005ull + inc_;
        uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
        uint32_t rot = uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }
    // Uniform in [0,1): the top 24 bits, so the result is never rounded up to 1.
    float uniform() { return float(next() >> 8) * 0x1p-24f; }
    glm::vec2 uniform2() { float a = uniform(); return {a, uniform()}; }
    glm::vec4 uniform4() {
        float a = uniform(), b = uniform(), c = uniform();
        return {a, b, c, uniform()};
    }

private:
    uint64_t state_, inc_;
};

inline glm::vec3 sample_uniform_sphere(glm::vec2 u) {
    float z = 1.f - 2.f * u.x;
    float r = std::sqrt(std::max(0.f, 1.f - z * z));
    float phi = 2.f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
constexpr float kUniformSpherePdf = 1.f / (4.f * kPi);

// Cosine-weighted direction around +z (Malley's method); pdf = cos(theta) / pi.
inline glm::vec3 sample_cosine_hemisphere(glm::vec2 u) {
    float r = std::sqrt(u.x);
    float phi = 2.f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.f, 1.f - u.x))};
}

// Veach 1997: the power heuristic (beta = 2) for one sample of each of two strategies.
inline float power_heuristic(float pdf_a, float pdf_b) {
    float a = pdf_a * pdf_a, b = pdf_b * pdf_b;
    return a + b > 0.f ? a / (a + b) : 0.f;
}

// An orthonormal basis with n as its z axis (Duff et al. 2017, "Building an Orthonormal
// Basis, Revisited").
inline void orthonormal_basis(const glm::vec3& n, glm::vec3& t, glm::vec3& b) {
    float sign = std::copysign(1.f, n.z);
    float a = -1.f / (sign + n.z);
    float c = n.x * n.y * a;
    t = {1.f + sign * n.x * n.x * a, sign * c, -sign * n.x};
    b = {c, sign + n.y * n.y * a, -n.y};
}

inline float max_component(const glm::vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }

}  // namespace strandlab
