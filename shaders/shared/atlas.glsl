// Addressing in the tiled visibility atlas: a model's pixel (in its possibly downscaled
// space) -> index of that pixel in the atlas (tiles are contiguous ATLAS_TILE^2 blocks).
#ifndef STRANDLAB_ATLAS_GLSL
#define STRANDLAB_ATLAS_GLSL
#include "shared/atlas_math.h"
uint atlas_pixel(ModelAtlasGpu a, uvec2 pix) { return atlas_index(a.tile_rect, a.atlas.x, pix); }
#endif
