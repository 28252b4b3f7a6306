// Dynamic re-bake of baked-sh (parameter `rebake_budget`, methods/baked_sh_rebake.h), shared
// by C++ and the GLSL passes baked_rebake_*.comp.glsl: the segment grid's header and limits,
// and the offline bake's ray set (methods/bake/baked_sh_bake.cpp, stratified_direction, with
// the Rng of methods/reference/sampling.h) rebuilt here so the GPU traces the same rays.
//
// The grid: a uniform grid over the CURRENT bounds of every hair vertex (with its radius) and
// every mesh vertex, REBAKE_GRID_RES cells along the longest axis (cubic cells), holding
// per cell the segments and mesh triangles whose bounding box overlaps it (count, prefix
// sum, scatter: methods/baked_sh_rebake_grid.h).
#ifndef STRANDLAB_BAKED_REBAKE_H
#define STRANDLAB_BAKED_REBAKE_H
#include "shared/prelude.h"
#ifdef __cplusplus
#include <cmath>
#define RB_FN inline
SL_NAMESPACE_BEGIN
using std::cos; using std::floor; using std::max; using std::sin; using std::sqrt;
using u64 = uint64_t;
#else
#define RB_FN
#define u64 uint64_t
#endif

// 64 cells along the longest axis: at the scenes' scale (hair and head about 0.5 m across) a
// cell is ~8 mm, half a segment of the 24-segment grooms, so a segment's box touches ~8-27
// cells and a ray walks at most ~110 cells; 64^3 cells keep the prefix sum within one
// 1024-wide block pass (REBAKE_SCAN_BLOCK * 1024 blocks >= 64^3).
SL_CONST uint REBAKE_GRID_RES = 64u;
SL_CONST uint REBAKE_MAX_CELLS = REBAKE_GRID_RES * REBAKE_GRID_RES * REBAKE_GRID_RES;
SL_CONST uint REBAKE_SCAN_BLOCK = 1024u;  // cells per workgroup of the scan (256 threads x 4)
SL_CONST uint REBAKE_SCAN_BLOCKS = REBAKE_MAX_CELLS / REBAKE_SCAN_BLOCK;
SL_CONST uint REBAKE_REF_TRIANGLE = 0x80000000u;  // a reference with this bit is a mesh triangle
SL_CONST uint REBAKE_REFS_PER_ITEM = 32u;  // reference capacity per segment and triangle (see the grid pass)

// Header of the buffer `baked_rebake_grid`.
struct RebakeGridGpu {
    uvec4 lo;    // xyz: min corner of this frame's bounds as order-preserving uints (rebake_float_key)
    uvec4 hi;    // xyz: max corner
    uvec4 refs;  // x: references this frame, y: capacity, z: frames whose re-bake was skipped
                 // because x > y (persistent), w: re-bakes done (persistent)
};

// A float as a uint whose unsigned order is the float's order (for atomicMin/Max).
RB_FN uint rebake_float_key(uint bits) { return (bits & 0x80000000u) != 0u ? ~bits : bits | 0x80000000u; }
RB_FN uint rebake_key_float_bits(uint key) { return (key & 0x80000000u) != 0u ? key & 0x7fffffffu : ~key; }

// splitmix64 and PCG32 exactly as methods/reference/sampling.h (Rng), for rebake_uniform.
RB_FN u64 rebake_splitmix64(u64 z) {
    z += 0x9e3779b97f4a7c15ul;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ul;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebul;
    return z ^ (z >> 31);
}

RB_FN uint rebake_pcg_output(u64 old) {
    uint xorshifted = uint(((old >> 18) ^ old) >> 27);
    uint rot = uint(old >> 59);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

// The first uniform() of Rng(key, index, seed): the constructor advances once, uniform()
// takes the second output's top 24 bits.
RB_FN float rebake_uniform(u64 key, u64 index, u64 seed) {
    u64 k = rebake_splitmix64(seed ^ rebake_splitmix64(key ^ rebake_splitmix64(index)));
    u64 inc = (rebake_splitmix64(k ^ 0x5851f42d4c957f2dul) << 1) | 1ul;
    u64 state = k + inc;
    state = state * 6364136223846793005ul + inc;  // the constructor's next()
    return float(rebake_pcg_output(state) >> 8) * 5.9604644775390625e-8f;  // 2^-24
}

// Direction i of n for a vertex (stratified_direction of baked_sh_bake.h: equal-area bands in
// z, golden-ratio spiral with a per-vertex phase, antithetic halves). The spiral's fraction is
// taken in float here (the CPU takes it in double): directions agree to ~1e-6.
RB_FN vec3 rebake_direction(uint i, uint n, u64 vertex, u64 seed) {
    float sign = 1.0f;
    if (i >= n - n / 2u) {
        i = n - 1u - i;
        sign = -1.0f;
    }
    float phase = rebake_uniform(vertex, 0xfffffffful, seed);
    float jitter = rebake_uniform(vertex, u64(i), seed);
    float z = 1.0f - 2.0f * (float(i) + jitter) / float(n);
    float r = sqrt(max(0.0f, 1.0f - z * z));
    float spiral = float(i) * 0.6180339887498949f + phase;
    float phi = 6.283185307179586f * (spiral - floor(spiral));
    return sign * vec3(r * cos(phi), r * sin(phi), z);
}

#ifdef __cplusplus
SL_NAMESPACE_END
#else
#undef u64
#endif
#undef RB_FN
#endif
