// The rasterizer's per-fragment rule in 32-bit integer arithmetic (issue 9, item 1), shared
// by the GPU rasterizer (RULE32 variant of stages/raster.comp.glsl) and its CPU twin.
//
// It is raster_math.h's segment_pixel evaluated incrementally. Per segment (rule32_setup,
// rule32_at: 64-bit products and three divisions, once) the two edge functions
//   tn = q . e  (along the segment)  and  cr = q x e  (across it),  q = pixel centre - a,
// become 32-bit values stepped by constant additions from pixel to pixel, and the depth's
// division da + (db - da) * tn / l2 becomes a quotient-remainder DDA (the remainder is kept
// in [0, L) and carries into the quotient). Per fragment: 32-bit adds and compares, and the
// float coverage of a hit (the same float expression as segment_pixel's).
//
// Exactness. The rule is segment_pixel's applied to the segment (a, a + (e' << s)), with
// e' = round(e / 2^s) and s >= 0 the smallest shift that keeps every value the loop meets
// below 2^30 in magnitude. s = 0 (the two rules agree on every sample) unless the segment is
// longer than about 1,700 px (2,048 px along an axis; about 800 px at the 4,096 px radius
// cap); then its far end moves by at most 2^s / 32 px per axis. NVIDIA GPUs emulate 64-bit
// integer products and divisions, which segment_pixel does for every fragment.
#ifndef STRANDLAB_RASTER_RULE32_H
#define STRANDLAB_RASTER_RULE32_H
#include "shared/raster_math.h"

#ifdef __cplusplus
#define precise
SL_NAMESPACE_BEGIN
#endif

struct Rule32 {
    ivec2 e;          // e' = round((b - a) / 2^shift), fixed point
    int shift;        // s
    int tn_end;       // L = |e'|^2 << s: inside along the segment when 0 <= tn < L
    int cr_max;       // inside across (distance below r + 1/2) when |cr| <= cr_max
    uint da;          // depth at a
    bool dz_neg;      // db < da
    int dz;           // |db - da|
    int zq_x, zr_x;   // the depth DDA's step per pixel in x: quotient, remainder in [0, L)
    int zq_y, zr_y;   // and in y
    int r;            // half width in 1/256 pixel (coverage)
    float cov_pow;    // 2^s: |q x (e' << s)| = |cr| * 2^s
    float cov_den;    // len * 16, as segment_pixel divides by
};

// The edge functions' values at one pixel (rule32_at) or stepped there.
struct Edge32 {
    int tn;   // q . e'
    int cr;   // q x e'
    uint zq;  // floor(|db - da| * tn / L), modulo 2^32 (exact where tn is in [0, L))
    int zr;   // the remainder, in [0, L)
};

// floor(n / d) for d > 0, with a 32-bit division when both fit (most segments).
SL_FN int64_t rule32_floor_div(int64_t n, int64_t d) {
    int64_t m = n >= 0 ? n : -1 - n;  // floor(n / d) = -1 - floor((-1 - n) / d) for n < 0
    int64_t q = (m < 0x7FFFFFFF && d < 0x7FFFFFFF) ? int64_t(int(m) / int(d)) : m / d;
    return n >= 0 ? q : -1 - q;
}

// The shift s of the segment (a, b) of half width r: the smallest that keeps every value the
// loop meets over raster_box's wide box below 2^30 (0 for all but very long or thick segments,
// whose box is then the wide one: raster_box).
SL_FN int rule32_shift(ivec2 a, ivec2 b, int r) {
    const int one = 1 << SUBPIXEL_BITS;
    int64_t ex = int64_t(b.x) - int64_t(a.x), ey = int64_t(b.y) - int64_t(a.y);
    // |q| along each axis over the wide box, one step past it included (the segment's bounds
    // grown by `pad` and rounded out to pixel centres).
    int pad = (r >> (8 - SUBPIXEL_BITS)) + one;
    int64_t qmax = max(abs(ex), abs(ey)) + int64_t(pad) + int64_t(one / 2 + one);
    const int64_t limit = int64_t(1) << 30;
    int s = 0;
    int64_t sx = ex, sy = ey;
    while (qmax * (abs(sx) + abs(sy)) >= limit || ((sx * sx + sy * sy) << s) >= limit) {
        s += 1;
        int64_t rnd = int64_t(1) << (s - 1);
        sx = (ex + rnd) >> s;
        sy = (ey + rnd) >> s;
    }
    return s;
}

// a, b: fixed-point endpoints; da, db: their 16-bit depths; r: half width in 1/256 pixel;
// s: rule32_shift(a, b, r).
SL_FN Rule32 rule32_setup(ivec2 a, ivec2 b, uint da, uint db, int r, int s) {
    const int one = 1 << SUBPIXEL_BITS;
    int64_t ex = int64_t(b.x) - int64_t(a.x), ey = int64_t(b.y) - int64_t(a.y);
    const int64_t limit = int64_t(1) << 30;
    int64_t sx = ex, sy = ey;
    if (s > 0) {
        int64_t rnd = int64_t(1) << (s - 1);
        sx = (ex + rnd) >> s;
        sy = (ey + rnd) >> s;
    }
    Rule32 R;
    R.e = ivec2(int(sx), int(sy));
    R.shift = s;
    int64_t l2 = sx * sx + sy * sy;
    int64_t L = l2 << s;
    R.tn_end = int(L);
    int64_t len = isqrt64(l2 << (2 * s));  // segment_pixel's len of the segment (a, a + (e' << s))
    // 16 |cr| 2^s < (r + 128) len  <=>  |cr| <= ((r + 128) len - 1) >> (4 + s); |cr| < 2^30.
    int64_t crm = (int64_t(r + 128) * len - 1) >> (SUBPIXEL_BITS + uint(s));
    R.cr_max = int(min(crm, limit));
    R.da = da;
    R.dz_neg = db < da;
    R.dz = int(R.dz_neg ? da - db : db - da);
    int64_t dz = int64_t(R.dz);
    R.zq_x = 0; R.zr_x = 0; R.zq_y = 0; R.zr_y = 0;
    if (L > 0) {
        int64_t nx = dz * int64_t(one) * sx, ny = dz * int64_t(one) * sy;
        int64_t qx = rule32_floor_div(nx, L), qy = rule32_floor_div(ny, L);
        R.zq_x = int(qx); R.zr_x = int(nx - qx * L);
        R.zq_y = int(qy); R.zr_y = int(ny - qy * L);
    }
    R.r = r;
    R.cov_pow = float(1 << s);
    R.cov_den = float(len) * float(one);
    return R;
}
SL_FN Rule32 rule32_setup(ivec2 a, ivec2 b, uint da, uint db, int r) {
    return rule32_setup(a, b, da, db, r, rule32_shift(a, b, r));
}

// The edge functions at pixel (px, py), which must lie in the rasterizer's box of the segment.
SL_FN Edge32 rule32_at(Rule32 R, ivec2 a, int px, int py) {
    const int one = 1 << SUBPIXEL_BITS;
    int64_t qx = int64_t(px) * one + one / 2 - a.x, qy = int64_t(py) * one + one / 2 - a.y;
    int64_t tn = qx * R.e.x + qy * R.e.y;
    Edge32 v;
    v.tn = int(tn);
    v.cr = int(qx * R.e.y - qy * R.e.x);
    v.zq = 0u;
    v.zr = 0;
    int64_t L = int64_t(R.tn_end);
    if (L > 0) {
        int64_t n = int64_t(R.dz) * tn;
        int64_t q = rule32_floor_div(n, L);
        v.zq = uint(q);  // modulo 2^32
        v.zr = int(n - q * L);
    }
    return v;
}

SL_FN Edge32 rule32_step(Rule32 R, Edge32 v, int dtn, int dcr, int zq, int zr) {
    v.tn += dtn;
    v.cr += dcr;
    v.zq += uint(zq);
    v.zr += zr;
    if (v.zr >= R.tn_end) {
        v.zr -= R.tn_end;
        v.zq += 1u;
    }
    return v;
}

// To the next pixel in x, in y.
SL_FN Edge32 rule32_step_x(Rule32 R, Edge32 v) {
    return rule32_step(R, v, R.e.x << SUBPIXEL_BITS, R.e.y << SUBPIXEL_BITS, R.zq_x, R.zr_x);
}
SL_FN Edge32 rule32_step_y(Rule32 R, Edge32 v) {
    return rule32_step(R, v, R.e.y << SUBPIXEL_BITS, -(R.e.x << SUBPIXEL_BITS), R.zq_y, R.zr_y);
}

// segment_pixel's sample of (a, a + (e' << s)) at the pixel whose edge values are v.
SL_FN PixelSample rule32_sample(Rule32 R, Edge32 v) {
    PixelSample s;
    s.hit = false;
    s.depth16 = 0u;
    s.coverage = 0.0f;
    s.t = 0.0f;
    if (uint(v.tn) >= uint(R.tn_end) || abs(v.cr) > R.cr_max) return s;
    s.hit = true;
    s.depth16 = R.dz_neg ? R.da - v.zq : R.da + v.zq;
    precise float d = float(abs(v.cr)) * R.cov_pow / R.cov_den;
    s.coverage = band_coverage(d, R.r);
    s.t = float(v.tn) / float(R.tn_end);
    return s;
}

// floor(n / d) for any d != 0 in 32 bits (rule32_floor_div wants d > 0).
SL_FN int rule32_floor_div_signed(int n, int d) {
    int q = n / d;  // truncated
    return (q * d != n && (n < 0) != (d < 0)) ? q - 1 : q;
}

// The column exit's lead bound (the raster's COLUMN_EXIT 2). A column's hits are the rows in
// [lo(x), hi(x)], lo(x) the largest of the conditions' lower edges, each linear in the column
// x: tn's with slope -e.x / e.y rows a column, cr's with e.y / e.x (a condition that does not
// depend on the row bounds none). So lo(x + 1) >= lo(x) + the smaller slope, and the first
// hit row f(x + 1) >= f(x) + floor(that slope) when f(x) is lo(x)'s first row, i.e. when the
// row above f(x) was tested and missed (f(x) below the box's top row).
SL_FN int rule32_lead_rows(Rule32 R) {
    int s = 1 << 30;
    if (R.e.y != 0) s = min(s, rule32_floor_div_signed(-R.e.x, R.e.y));
    if (R.e.x != 0) s = min(s, rule32_floor_div_signed(R.e.y, R.e.x));
    return s;
}

// The row (of the box's h) where the next column's tests start: below the rows the bound
// rules out, given this column's first hit row `first` (-1: none, 0: the top row, where the
// bound says nothing).
SL_FN int rule32_lead_start(int first, int lead, int h) { return first > 0 ? clamp(first + lead, 0, h - 1) : 0; }

// The column exit's exact spans (the raster's COLUMN_EXIT 3): each of the rule's two
// conditions, lo <= E + j * Ey <= hi over a column's rows j (E: the edge value at the
// column's top row, stepped by Ex a column), holds on the rows floor(nf / d) .. floor(nl / d)
// (d = |Ey| > 0; nf, nl affine in the column), stepped column by column as quotient and
// remainder in [0, d), with no division after the setup. d = 0: the condition does not
// depend on the row (all rows or none, from E). Every value stays below 2^31: the edge values
// below 2^30 (rule32_shift), d >= 16 when non-zero.
struct RowBounds {
    int qf, rf;  // the first row: quotient and remainder of nf / d
    int ql, rl;  // the last row: of nl / d
    int dq, dr;  // the numerators' step a column, divided by d
    int d;
};

SL_FN RowBounds rule32_row_bounds(int e0, int ex, int ey, int lo, int hi) {
    RowBounds b;
    b.d = ey > 0 ? ey : -ey;
    b.qf = 0; b.rf = 0; b.ql = 0; b.rl = 0; b.dq = 0; b.dr = 0;
    if (ey == 0) return b;
    // ey > 0: j >= ceil((lo - e) / ey), j <= floor((hi - e) / ey); ey < 0: the same of (e - hi) / d
    // and (e - lo) / d. ceil(n / d) = floor((n + d - 1) / d).
    int64_t d = b.d, e = e0;
    int64_t nf = ey > 0 ? int64_t(lo) - e + d - 1 : e - int64_t(hi) + d - 1;
    int64_t nl = ey > 0 ? int64_t(hi) - e : e - int64_t(lo);
    int64_t step = ey > 0 ? -int64_t(ex) : int64_t(ex);
    int64_t q = rule32_floor_div(nf, d);
    b.qf = int(q); b.rf = int(nf - q * d);
    q = rule32_floor_div(nl, d);
    b.ql = int(q); b.rl = int(nl - q * d);
    q = rule32_floor_div(step, d);
    b.dq = int(q); b.dr = int(step - q * d);
    return b;
}

SL_FN RowBounds rule32_row_bounds_step(RowBounds b) {
    b.qf += b.dq;
    b.rf += b.dr;
    if (b.rf >= b.d) { b.rf -= b.d; b.qf += 1; }
    b.ql += b.dq;
    b.rl += b.dr;
    if (b.rl >= b.d) { b.rl -= b.d; b.ql += 1; }
    return b;
}

// Both conditions' bounds of a segment: tn's (0 <= tn <= L - 1) and cr's (|cr| <= cr_max), from
// the edge values `top` at a column's top row.
struct Spans32 {
    RowBounds tn, cr;
};
SL_FN Spans32 rule32_spans(Rule32 R, Edge32 top) {
    const int one = 1 << SUBPIXEL_BITS;
    Spans32 s;
    // rule32_step_x / _y: tn += e.x * 16 a column, e.y * 16 a row; cr += e.y * 16, -e.x * 16.
    s.tn = rule32_row_bounds(top.tn, R.e.x * one, R.e.y * one, 0, R.tn_end - 1);
    s.cr = rule32_row_bounds(top.cr, R.e.y * one, -R.e.x * one, -R.cr_max, R.cr_max);
    return s;
}
SL_FN Spans32 rule32_spans_step(Spans32 s) {
    s.tn = rule32_row_bounds_step(s.tn);
    s.cr = rule32_row_bounds_step(s.cr);
    return s;
}

// The rows [x, y] of a column of h rows whose pixels the rule hits (x > y: none); `top`: the
// edge values at its top row.
SL_FN ivec2 rule32_span_rows(Spans32 s, Rule32 R, Edge32 top, int h) {
    int first = 0, last = h - 1;
    if (s.tn.d == 0) {
        if (top.tn < 0 || top.tn > R.tn_end - 1) return ivec2(1, 0);
    } else {
        first = max(first, s.tn.qf);
        last = min(last, s.tn.ql);
    }
    if (s.cr.d == 0) {
        if (abs(top.cr) > R.cr_max) return ivec2(1, 0);
    } else {
        first = max(first, s.cr.qf);
        last = min(last, s.cr.ql);
    }
    return ivec2(first, last);
}

#ifdef __cplusplus
SL_NAMESPACE_END
#undef precise
#endif
#endif
