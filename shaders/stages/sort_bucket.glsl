// The counting sort's screen bucket of a segment, from its endpoints' clip entries (unpacked,
// clip_data): the bucket of its midpoint pixel, clamped to the screen. cull counts each
// visible segment in it; sort_scatter recomputes it to place the segment, so no per-segment
// bucket is stored between them.
#ifndef STRANDLAB_SORT_BUCKET_GLSL
#define STRANDLAB_SORT_BUCKET_GLSL
uint sort_bucket(ivec4 c0, ivec4 c1, uvec2 screen, uint buckets_per_row) {
    ivec2 p0 = c0.xy >> SUBPIXEL_BITS, p1 = c1.xy >> SUBPIXEL_BITS;
    ivec2 mid = clamp((p0 + p1) >> 1, ivec2(0), ivec2(screen) - 1);
    return uint(mid.y) / SORT_BUCKET * buckets_per_row + uint(mid.x) / SORT_BUCKET;
}
#endif
