// The layout of `segment_visible` (one bit per segment, written by cull.comp.glsl), for C++
// and GLSL: each model's bits start on a 32-bit word boundary.
#ifndef STRANDLAB_SEGMENT_VISIBLE_H
#define STRANDLAB_SEGMENT_VISIBLE_H
#include "shared/prelude.h"

#ifdef __cplusplus
#define SL_FN8 inline
#else
#define SL_FN8
#endif

SL_NAMESPACE_BEGIN

// The word holding segment `seg`'s bit; `vertices` is the model's ModelGpu.vertices (x: first
// vertex, w: groom index, which pads each model to its own words).
SL_FN8 uint segment_visible_word(uvec4 vertices, uint seg) { return vertices.x / 32u + vertices.w + seg / 32u; }

SL_NAMESPACE_END
#undef SL_FN8
#endif
