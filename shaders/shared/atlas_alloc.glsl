// The atlas allocation rule (stages/atlas_alloc.comp.glsl), shared with the cull pass, which
// needs an upper bound on the downscale before the real bounds are known.
#ifndef STRANDLAB_ATLAS_ALLOC_GLSL
#define STRANDLAB_ATLAS_ALLOC_GLSL

// Tiles (x0, y0, nx, ny) of the model's downscaled space covering pixel bounds b.
uvec4 atlas_rect_for(ivec4 b, uvec2 screen, uint shift) {
    // Pad by the widest strand's footprint; clip to the screen.
    ivec2 lo = max(b.xy - 2, ivec2(0));
    ivec2 hi = min(b.zw + 2, ivec2(screen) - 1);
    if (hi.x < lo.x || hi.y < lo.y) return uvec4(0);
    uint tile = ATLAS_TILE << shift;
    uvec2 t0 = uvec2(lo) / tile, t1 = uvec2(hi) / tile;
    return uvec4(t0, t1 - t0 + 1u);
}
#endif
