// The packed per-vertex entries of two drawn-vertex buffers (ModelGpu.render), for C++ and
// GLSL: `clip_vertices` (the transform's cache, read by cull, raster and compose) and
// `shaded` (shade's radiance, read by compose). Packed exactly, so every result is the one
// the 16-byte entries gave: 12 bytes each instead of 16 (the talk's render data is a
// per-vertex budget). Structs of three scalars keep a 12-byte stride in std430 and in C++.
// `shaded` may instead hold one RGB9E5 word a vertex (pipeline.shaded_format=rgb9e5, lossy:
// 4 bytes); the shaders then read and write it as uint words (FrameGpu.lights.z).
#ifndef STRANDLAB_DRAWN_VERTEX_H
#define STRANDLAB_DRAWN_VERTEX_H
#include "shared/prelude.h"

#ifdef __cplusplus
#define SL_FN7 inline
#else
#define SL_FN7
#endif

SL_NAMESPACE_BEGIN
#ifdef __cplusplus
using namespace glm;
#endif

SL_CONST uint SHADED_FLOAT = 0u;   // three floats a vertex (ShadedVertex), exact
SL_CONST uint SHADED_RGB9E5 = 1u;  // one word: 9-bit mantissas and a shared 5-bit exponent

// Fixed-point screen coordinates are clamped to +-GUARD_BAND (gpu_types.h), 2^18: biased by
// 2^19 they take 20 bits, which leaves 12 bits of each word for the 17 of depth16 | valid << 16.
SL_CONST int CLIP_BIAS = 1 << 19;

struct ClipVertex {
    uint x_depth;           // bits 0-19: x + CLIP_BIAS; 20-31: depth16 bits 0-11
    uint y_depth;           // bits 0-19: y + CLIP_BIAS; 20-23: depth16 bits 12-15; 24: valid
    uint radius;            // floatBits(projected radius, pixels)
};

// SHADED_FLOAT's entry: the three float words shade.comp.glsl writes a vertex (the shaders
// index them as uint words, so one buffer layout serves both formats).
struct ShadedVertex {
    float r, g, b;          // outgoing radiance of the vertex
};

// From the unpacked form: x, y screen position << SUBPIXEL_BITS; z depth16 | valid << 16;
// w floatBits(radius px).
SL_FN7 ClipVertex pack_clip(ivec4 d) {
    uint z = uint(d.z);
    ClipVertex c;
    c.x_depth = uint(d.x + CLIP_BIAS) | ((z & 0xFFFu) << 20);
    c.y_depth = uint(d.y + CLIP_BIAS) | ((z >> 12) << 20);
    c.radius = uint(d.w);
    return c;
}

SL_FN7 ivec4 clip_data(ClipVertex c) {
    return ivec4(int(c.x_depth & 0xFFFFFu) - CLIP_BIAS, int(c.y_depth & 0xFFFFFu) - CLIP_BIAS,
                 int((c.x_depth >> 20) | ((c.y_depth >> 20) << 12)), int(c.radius));
}

// RGB9E5 as EXT_texture_shared_exponent defines it (N = 9 mantissa bits, bias B = 15,
// Emax = 31): negative values clamp to 0, values above 65408 to 65408; each channel keeps
// its value to within half a unit of 2^(e - 24), e the shared exponent.
SL_FN7 uint pack_rgb9e5(vec3 c) {
    const float max_value = 65408.0f;  // (2^9 - 1) / 2^9 * 2^(31 - 15)
    vec3 rc = clamp(c, vec3(0.0f), vec3(max_value));
    float maxc = max(rc.x, max(rc.y, rc.z));
    int e = max(-16, int(floor(log2(max(maxc, 1e-30f))))) + 16;  // max(-B - 1, floor(log2)) + 1 + B
    float scale = exp2(float(e - 24));                              // 2^(e - B - N)
    if (floor(maxc / scale + 0.5f) >= 512.0f) {
        e += 1;
        scale *= 2.0f;
    }
    uvec3 m = uvec3(floor(rc / scale + 0.5f));
    return m.x | (m.y << 9) | (m.z << 18) | (uint(e) << 27);
}

SL_FN7 vec3 unpack_rgb9e5(uint w) {
    float scale = exp2(float(int(w >> 27) - 24));
    return vec3(float(w & 511u), float((w >> 9) & 511u), float((w >> 18) & 511u)) * scale;
}

SL_NAMESPACE_END
#undef SL_FN7
#endif
