// Atlas addressing and per-segment setup shared by C++ and GLSL.
#ifndef STRANDLAB_ATLAS_MATH_H
#define STRANDLAB_ATLAS_MATH_H
#include "shared/gpu_types.h"
#ifdef __cplusplus
#include <cstring>
#define SL_FN2 inline
SL_NAMESPACE_BEGIN
using glm::min;
inline float intBitsToFloat(int i) { float f; std::memcpy(&f, &i, 4); return f; }
#else
#define SL_FN2
#endif

// tile_rect: x0, y0, nx, ny (tiles); first_tile: the model's first atlas tile; pix: a pixel
// inside the rect, in the model's space.
SL_FN2 uint atlas_index(uvec4 tile_rect, uint first_tile, uvec2 pix) {
    uint tx = pix.x / ATLAS_TILE - tile_rect.x, ty = pix.y / ATLAS_TILE - tile_rect.y;
    uint tile = first_tile + ty * tile_rect.z + tx;
    return tile * ATLAS_TILE * ATLAS_TILE + (pix.y % ATLAS_TILE) * ATLAS_TILE + (pix.x % ATLAS_TILE);
}

// Half width in 1/256 pixel of the segment between two cached vertices (radius bits in w).
SL_FN2 int segment_half_width(int w0, int w1, uint shift) {
    float r = 0.5f * (intBitsToFloat(w0) + intBitsToFloat(w1));
    return int(min(r, 4096.0f) * 256.0f + 0.5f) >> shift;
}

#ifdef __cplusplus
SL_NAMESPACE_END
#endif
#endif
