// GLSL helpers of the re-bake's segment grid (shaders/methods/baked_rebake.h): its layout
// from this frame's bounds, and the cells an axis-aligned box overlaps. The count and the
// scatter pass walk the same cells with these, so their references agree.
#ifndef STRANDLAB_BAKED_REBAKE_GRID_GLSL
#define STRANDLAB_BAKED_REBAKE_GRID_GLSL
#include "methods/baked_rebake.h"

struct RebakeLayout {
    vec3 lo;
    float cell;   // cubic cells
    ivec3 dims;
};

float rebake_key_to_float(uint key) { return uintBitsToFloat(rebake_key_float_bits(key)); }

RebakeLayout rebake_layout(RebakeGridGpu g) {
    RebakeLayout l;
    vec3 lo = vec3(rebake_key_to_float(g.lo.x), rebake_key_to_float(g.lo.y), rebake_key_to_float(g.lo.z));
    vec3 hi = vec3(rebake_key_to_float(g.hi.x), rebake_key_to_float(g.hi.y), rebake_key_to_float(g.hi.z));
    vec3 extent = max(hi - lo, vec3(0.0));
    float longest = max(extent.x, max(extent.y, extent.z));
    // Slightly larger than longest / RES, so the far corner falls inside the last cell.
    l.cell = max(longest, 1e-6) / float(REBAKE_GRID_RES) * 1.0001;
    l.lo = lo;
    l.dims = clamp(ivec3(ceil(extent / l.cell)), ivec3(1), ivec3(int(REBAKE_GRID_RES)));
    return l;
}

ivec3 rebake_cell_of(RebakeLayout l, vec3 p) { return clamp(ivec3(floor((p - l.lo) / l.cell)), ivec3(0), l.dims - 1); }

uint rebake_cell_index(RebakeLayout l, ivec3 c) { return uint(c.x + l.dims.x * (c.y + l.dims.y * c.z)); }

uint rebake_cell_count(RebakeLayout l) { return uint(l.dims.x * l.dims.y * l.dims.z); }

// The box of a segment (capsule of radius r) or a triangle, padded by a thousandth of a cell
// against rounding: a hit point computed on the surface must lie in a cell that lists it.
void rebake_box_cells(RebakeLayout l, vec3 bmin, vec3 bmax, out ivec3 c0, out ivec3 c1) {
    float pad = 1e-3 * l.cell;
    c0 = rebake_cell_of(l, bmin - pad);
    c1 = rebake_cell_of(l, bmax + pad);
}

#endif
