// A small deterministic generator for asset generation: splitmix64 (Steele, Lea and Flood
// 2014), identical on every platform (std distributions are not), so a seed always gives
// the same groom.
#pragma once
#include <cstdint>

namespace strandlab {

struct SplitMix64 {
    uint64_t s;
    explicit SplitMix64(uint64_t seed) : s(seed) {}
    uint64_t next() {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    float uniform() { return float(next() >> 40) * (1.f / 16777216.f); }  // [0, 1)
    float range(float a, float b) { return a + (b - a) * uniform(); }
};

}  // namespace strandlab
