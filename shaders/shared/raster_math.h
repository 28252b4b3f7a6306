// The per-pixel rule of the software rasterizer, shared by the GPU rasterizer
// (stages/raster.comp.glsl) and the plain CPU rasterizer the tests hold it against.
// Which pixels a segment touches and the depth it writes are decided in integer
// arithmetic (fixed-point positions), so the two agree exactly; coverage is float.
//
// A segment is a trapezoid: the band of half width r around [a, b]. A pixel belongs to the
// segment when the projection of its centre falls in [a, b) (half open, so joints are not
// counted twice) and its distance d to the line is below r + 1/2 (conservative along the
// normal; decided in integers). Coverage is the 1D overlap of the pixel [-1/2, 1/2] with the band [d - r, d + r].
#ifndef STRANDLAB_RASTER_MATH_H
#define STRANDLAB_RASTER_MATH_H
#include "shared/gpu_types.h"

#ifdef __cplusplus
#include <cmath>
#include <cstdlib>
#define SL_FN inline
#define precise
SL_NAMESPACE_BEGIN
using std::abs; using std::sqrt; using glm::clamp; using glm::min; using glm::max;
#else
#define SL_FN
#endif

struct PixelSample {
    bool hit;
    uint depth16;    // interpolated 16-bit renormalized depth
    float coverage;  // fraction of the pixel covered, [0, 1]
    float t;         // position along the segment, [0, 1) (shading interpolation)
};

// floor(sqrt(n)) exactly, for n >= 0 (the float estimate is corrected in integers).
SL_FN int64_t isqrt64(int64_t n) {
    int64_t s = int64_t(sqrt(float(n)));
    while (s > 0 && s * s > n) s -= 1;
    while ((s + 1) * (s + 1) <= n) s += 1;
    return s;
}

// Coverage of a pixel whose centre is d pixels from the line by the band of half width r
// (1/256 pixel): the 1D overlap of [-1/2, 1/2] with [d - r, d + r].
SL_FN float band_coverage(float d, int r) {
    precise float w = float(r) * (1.0f / 256.0f);
    precise float cov = min(0.5f, d + w) - max(-0.5f, d - w);
    return clamp(cov, 0.0f, 1.0f);
}

// a, b: fixed-point endpoints; da, db: their 16-bit depths; r: half width in 1/256 pixel;
// len: isqrt64(|b - a|^2) (precomputed per segment); (px, py): the pixel.
SL_FN PixelSample segment_pixel(ivec2 a, ivec2 b, uint da, uint db, int r, int64_t len, int px, int py) {
    PixelSample s;
    s.hit = false;
    s.depth16 = 0u;
    s.coverage = 0.0f;
    s.t = 0.0f;
    const int one = 1 << SUBPIXEL_BITS;
    int64_t ex = int64_t(b.x - a.x), ey = int64_t(b.y - a.y);
    int64_t qx = int64_t(px * one + one / 2 - a.x), qy = int64_t(py * one + one / 2 - a.y);
    int64_t l2 = ex * ex + ey * ey;
    if (l2 == 0) return s;  // zero-length segment: no area
    int64_t tn = qx * ex + qy * ey;
    if (tn < 0 || tn >= l2) return s;
    int64_t cr = abs(qx * ey - qy * ex);
    // d < r + 1/2 pixel, in integers: d = cr / (len * one) pixels, r in 1/256 pixel.
    if (int64_t(256 / one) * cr >= int64_t(r + 128) * len) return s;
    precise float d = float(cr) / (float(len) * float(one));
    s.coverage = band_coverage(d, r);
    s.hit = true;
    s.t = float(tn) / float(l2);
    s.depth16 = uint(int64_t(da) + (int64_t(db) - int64_t(da)) * tn / l2);
    return s;
}

// Vertices from a segment's first vertex to its last (0: no segment starts there). With
// vertex stride 2 (LOD, far models) segments join even vertices of a strand, v..v+2; a
// strand with an odd number of segments ends with a single one.
SL_FN uint segment_span(uint stride, uint flags0, uint flags1) {
    if ((flags0 & VERTEX_HAS_NEXT) == 0u) return 0u;
    if (stride < 2u) return 1u;
    if ((flags0 & VERTEX_ODD) != 0u) return 0u;
    return (flags1 & VERTEX_HAS_NEXT) != 0u ? 2u : 1u;
}

// The pixels a segment's rule can hit, clipped by the caller. A hit's centre lies within
// (r / 256 + 1/2) px of a point of the segment (tn in [0, l2) puts the foot on it; 16 cr <
// (r + 128) len with len <= |e| bounds the distance), so along each axis, in subpixels, within
// r / 16 + 8 < r_sub + 9 of [min, max] (r_sub = r >> 4), and being integers within r_sub + 8:
// pixel i (centre 16 i + 8) from ceil((min - r_sub - 16) / 16) to floor((max + r_sub) / 16).
// The box grown by a whole pixel each way, as before this bound (one column and row more on
// each side: 1.32x the pixels tested on the rule test's hair-like segments), stays for
// rule32's shifted segments (`wide`:
// their far end moves by up to 2^(s-1) subpixels). tests/stages/test_raster_rule32.cpp checks
// that no hit of either rule falls outside.
struct PixelBox {
    ivec2 lo, hi;  // inclusive; empty when hi < lo on an axis
};
SL_FN PixelBox raster_box(ivec2 a, ivec2 b, int r, bool wide) {
    const int one = 1 << SUBPIXEL_BITS;
    const int r_sub = r >> (8 - SUBPIXEL_BITS), bits = int(SUBPIXEL_BITS);
    PixelBox box;
    if (wide) {
        box.lo = (min(a, b) - (r_sub + one)) >> bits;
        box.hi = (max(a, b) + (r_sub + one)) >> bits;
    } else {
        box.lo = (min(a, b) - (r_sub + 1)) >> bits;  // ceil((x - r_sub - 16) / 16)
        box.hi = (max(a, b) + r_sub) >> bits;
    }
    return box;
}

SL_FN uint make_payload(uint depth16, uint segment) {
    return ((depth16 >> (16u - DEPTH_BITS)) << SEGMENT_BITS) | (segment & SEGMENT_MASK);
}

// Linear view depth of a 16-bit renormalized depth (for the test against the mesh depth).
SL_FN float depth16_to_view(uint depth16, vec4 depth_range) {
    precise float f = float(depth16) * (1.0f / 65535.0f);
    precise float z = depth_range.x + (depth_range.y - depth_range.x) * f;
    return z;
}

#ifdef __cplusplus
SL_NAMESPACE_END
#undef precise
#endif
#endif
