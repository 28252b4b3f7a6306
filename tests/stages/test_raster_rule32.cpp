// The 32-bit incremental rule (shaders/shared/raster_rule32.h) is segment_pixel's rule of the
// segment (a, a + (e' << s)): every field of every sample equal, on random segments stepped
// over the rasterizer's box as the GPU steps them. For s = 0 (every segment shorter than
// about 1,700 px) that is segment_pixel itself, so swapping the rules changes no atlas bit.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <random>

#include "shared/raster_math.h"
#include "shared/raster_rule32.h"

using namespace strandlab::shader;

namespace {

bool same(const PixelSample& x, const PixelSample& y) {
    return x.hit == y.hit && x.depth16 == y.depth16 && std::memcmp(&x.coverage, &y.coverage, 4) == 0 &&
           std::memcmp(&x.t, &y.t, 4) == 0;
}

struct Stats {
    size_t samples = 0, hits = 0, shifted = 0, mismatches = 0;
};

// Steps rule32 over the box (clipped to `window`, as the screen clips it) and compares each
// pixel with segment_pixel of the snapped segment.
void compare_segment(glm::ivec2 a, glm::ivec2 b, uint32_t da, uint32_t db, int r, glm::ivec2 wlo, glm::ivec2 whi,
                     Stats& st) {
    const int one = 1 << SUBPIXEL_BITS;
    int pad = (r >> (8 - SUBPIXEL_BITS)) + one;
    glm::ivec2 lo = glm::max((glm::min(a, b) - pad) >> int(SUBPIXEL_BITS), wlo);
    glm::ivec2 hi = glm::min((glm::max(a, b) + pad) >> int(SUBPIXEL_BITS), whi);
    if (hi.x < lo.x || hi.y < lo.y) return;
    Rule32 rule = rule32_setup(a, b, da, db, r);
    glm::ivec2 bs = a + glm::ivec2(rule.e.x << rule.shift, rule.e.y << rule.shift);
    if (rule.shift == 0) EXPECT_EQ(bs, b);
    st.shifted += rule.shift > 0;
    int64_t l2 = int64_t(bs.x - a.x) * (bs.x - a.x) + int64_t(bs.y - a.y) * (bs.y - a.y);
    int64_t len = isqrt64(l2);
    Edge32 col = rule32_at(rule, a, lo.x, lo.y);
    for (int x = lo.x; x <= hi.x; ++x, col = rule32_step_x(rule, col)) {
        Edge32 cur = col;
        for (int y = lo.y; y <= hi.y; ++y, cur = rule32_step_y(rule, cur)) {
            PixelSample got = rule32_sample(rule, cur), want = segment_pixel(a, bs, da, db, r, len, x, y);
            ++st.samples;
            st.hits += want.hit;
            if (!same(got, want)) {
                if (++st.mismatches <= 5)
                    ADD_FAILURE() << "a " << a.x << "," << a.y << " b " << b.x << "," << b.y << " r " << r << " pixel "
                                  << x << "," << y << ": hit " << got.hit << "/" << want.hit << " depth " << got.depth16
                                  << "/" << want.depth16 << " coverage " << got.coverage << "/" << want.coverage;
            }
        }
    }
}

}  // namespace

TEST(RasterRule32, EqualsSegmentPixelOnHairLikeSegments) {
    // Short segments (up to 40 px) of hair widths (down to the 1/256 px floor) at any depth slope.
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> pos(-64 * 16, 600 * 16), dir(-40 * 16, 40 * 16), width(0, 600), depth(0, 65535);
    Stats st;
    for (int i = 0; i < 4000; ++i) {
        glm::ivec2 a(pos(rng), pos(rng));
        glm::ivec2 b = a + glm::ivec2(dir(rng), dir(rng)) / (1 + i % 7);  // many below a pixel
        if (i % 50 == 0) b = a;                                           // zero length
        compare_segment(a, b, uint32_t(depth(rng)), uint32_t(depth(rng)), width(rng) / (1 + i % 5), {0, 0},
                        {511, 511}, st);
    }
    EXPECT_EQ(st.mismatches, 0u);
    EXPECT_EQ(st.shifted, 0u);
    EXPECT_GT(st.hits, 20000u);
}

TEST(RasterRule32, EqualsTheSnappedSegmentWhenLongOrThick) {
    // Long segments across the guard band and very thick ones, seen through a 64 px window,
    // so that the edge functions are shifted (s > 0).
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> pos(-GUARD_BAND, GUARD_BAND), width(0, 4096 * 256), depth(0, 65535);
    std::uniform_int_distribution<int> win(0, 1000);
    Stats st;
    for (int i = 0; i < 300; ++i) {
        glm::ivec2 a(pos(rng), pos(rng)), b(pos(rng), pos(rng));
        int r = i % 3 == 0 ? width(rng) : width(rng) / 4096;
        // A window the segment crosses: around a point on it.
        float f = float(i % 17) / 16.0f;
        glm::ivec2 mid = (a + glm::ivec2(glm::vec2(b - a) * f)) >> int(SUBPIXEL_BITS);
        glm::ivec2 wlo = mid - 32 + glm::ivec2(win(rng) % 9 - 4), whi = wlo + 63;
        compare_segment(a, b, uint32_t(depth(rng)), uint32_t(depth(rng)), r, wlo, whi, st);
    }
    EXPECT_EQ(st.mismatches, 0u);
    EXPECT_GT(st.shifted, 200u);
    EXPECT_GT(st.hits, 10000u);
}

// raster_box, the pixels the rasterizer tests, holds every hit of the rule: segment_pixel's
// hits over a box 3 px wider than the old one (the bounds grown by r + 1 px) all lie in the
// tight box (and, for shifted segments, the snapped segment's in the wide one), the tight box
// is attained (hits on its edges) and it tests far fewer pixels than the old.
TEST(RasterRule32, RasterBoxHoldsEveryHit) {
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> pos(-64 * 16, 600 * 16), dir(-40 * 16, 40 * 16), width(0, 600), depth(0, 65535);
    const int one = 1 << SUBPIXEL_BITS;
    size_t hits = 0, outside = 0, on_edge = 0, tight_area = 0, old_area = 0, shifted = 0, hair_hits = 0;
    for (int i = 0; i < 3000; ++i) {
        glm::ivec2 a(pos(rng), pos(rng));
        glm::ivec2 b = a + glm::ivec2(dir(rng), dir(rng)) / (1 + i % 7);
        int r = width(rng) / (1 + i % 5);
        if (i % 100 == 0) {  // long and thick: shifted (s > 0), the wide box
            b = a + glm::ivec2(dir(rng), dir(rng)) * 90;
            r = width(rng) * 600;
        }
        const int s = rule32_shift(a, b, r);
        shifted += s > 0;
        const PixelBox box = raster_box(a, b, r, s > 0);
        if (s == 0 && i % 100 != 0) {  // the hair-like ones
            const PixelBox old = raster_box(a, b, r, true);
            tight_area += size_t(std::max(box.hi.x - box.lo.x + 1, 0)) * std::max(box.hi.y - box.lo.y + 1, 0);
            old_area += size_t(old.hi.x - old.lo.x + 1) * (old.hi.y - old.lo.y + 1);
        }
        Rule32 rule = rule32_setup(a, b, uint32_t(depth(rng)), uint32_t(depth(rng)), r, s);
        glm::ivec2 bs = a + glm::ivec2(rule.e.x << rule.shift, rule.e.y << rule.shift);  // b itself when s = 0
        int64_t len = isqrt64(int64_t(bs.x - a.x) * (bs.x - a.x) + int64_t(bs.y - a.y) * (bs.y - a.y));
        const int pad = (r >> (8 - SUBPIXEL_BITS)) + one + 3 * one;
        glm::ivec2 lo = (glm::min(a, bs) - pad) >> int(SUBPIXEL_BITS), hi = (glm::max(a, bs) + pad) >> int(SUBPIXEL_BITS);
        if (s > 0) {  // far too many pixels: the part around the far end, where the snapping moves it
            lo = glm::max(lo, (bs >> int(SUBPIXEL_BITS)) - 40);
            hi = glm::min(hi, (bs >> int(SUBPIXEL_BITS)) + 40);
        }
        const bool hair = s == 0 && i % 100 != 0;  // the segments whose areas are compared
        bool edge = false;
        for (int x = lo.x; x <= hi.x; ++x)
            for (int y = lo.y; y <= hi.y; ++y) {
                if (!segment_pixel(a, bs, 0, 0, r, len, x, y).hit) continue;
                ++hits;
                hair_hits += hair;
                bool in = x >= box.lo.x && x <= box.hi.x && y >= box.lo.y && y <= box.hi.y;
                if (!in && ++outside <= 5)
                    ADD_FAILURE() << "a " << a.x << "," << a.y << " b " << b.x << "," << b.y << " r " << r << " s " << s
                                  << ": hit " << x << "," << y << " outside " << box.lo.x << ".." << box.hi.x << ", "
                                  << box.lo.y << ".." << box.hi.y;
                edge |= s == 0 && (x == box.lo.x || x == box.hi.x || y == box.lo.y || y == box.hi.y);
            }
        on_edge += edge;
    }
    EXPECT_EQ(outside, 0u);
    EXPECT_GT(hits, 20000u);
    EXPECT_GT(shifted, 10u);
    EXPECT_GT(on_edge, 1000u) << "the tight box must be attained";
    EXPECT_LT(double(tight_area), 0.8 * double(old_area)) << "the tight box must test fewer pixels";
    std::printf("tight box: %.3f of the old box's pixels (%.2f against %.2f pixels tested a hit), %zu of 3000 "
                "segments hit its edge\n",
                double(tight_area) / double(old_area), double(tight_area) / double(hair_hits),
                double(old_area) / double(hair_hits), on_edge);
}

// A random segment and the raster's box of it for the column-exit tests: hair-like (up to
// 40 px, many below a pixel), every 50th of zero length, every 100th long and thick (shifted
// edge functions; its box cut to 200 px), every 37th horizontal or vertical (a condition flat
// over the rows), and every third box clipped at its top left as the screen and tiles clip it.
namespace {
struct BoxedSegment {
    glm::ivec2 a, b;
    int r, s;
    PixelBox box;
};
BoxedSegment random_boxed_segment(std::mt19937& rng, int i) {
    std::uniform_int_distribution<int> pos(-64 * 16, 600 * 16), dir(-40 * 16, 40 * 16), width(0, 600), win(-8, 8);
    BoxedSegment g;
    g.a = glm::ivec2(pos(rng), pos(rng));
    g.b = g.a + glm::ivec2(dir(rng), dir(rng)) / (1 + i % 7);
    g.r = width(rng) / (1 + i % 5);
    if (i % 50 == 0) g.b = g.a;
    if (i % 100 == 1) {
        g.b = g.a + glm::ivec2(dir(rng), dir(rng)) * 90;
        g.r = width(rng) * 600;
    }
    if (i % 37 == 2) g.b.y = g.a.y;
    if (i % 37 == 3) g.b.x = g.a.x;
    g.s = rule32_shift(g.a, g.b, g.r);
    g.box = raster_box(g.a, g.b, g.r, g.s > 0);
    if (i % 3 == 0) g.box.lo += glm::ivec2(std::max(win(rng), 0), std::max(win(rng), 0));
    if (g.s > 0) g.box.hi = glm::min(g.box.hi, g.box.lo + 200);
    return g;
}

// The rule's verdict at every pixel of the segment's box, stepped pixel by pixel as the naive
// loop steps it: hits[x][y] for box column x and row y (empty where the box is).
std::vector<std::vector<char>> pixel_hits(const Rule32& rule, const BoxedSegment& g) {
    const int w = g.box.hi.x - g.box.lo.x + 1, h = g.box.hi.y - g.box.lo.y + 1;
    std::vector<std::vector<char>> hits(size_t(std::max(w, 0)), std::vector<char>(size_t(std::max(h, 0)), 0));
    Edge32 col = rule32_at(rule, g.a, g.box.lo.x, g.box.lo.y);
    for (int x = 0; x < w; ++x, col = rule32_step_x(rule, col)) {
        Edge32 cur = col;
        for (int y = 0; y < h; ++y, cur = rule32_step_y(rule, cur)) hits[size_t(x)][size_t(y)] = rule32_sample(rule, cur).hit;
    }
    return hits;
}
}  // namespace

// Column exit 2's bound (rule32_lead_rows): a column's first hit row is at least the previous
// column's first hit row plus the bound, when that hit was below the box's top row. Checked
// against every pixel of the box of random segments, the raster's box clipped by random
// windows as the screen and the tiles clip it.
TEST(RasterRule32, LeadRowsNeverSkipAHit) {
    std::mt19937 rng(13);
    size_t columns = 0, bounded = 0, skipped_rows = 0, violations = 0;
    for (int i = 0; i < 20000; ++i) {
        const BoxedSegment g = random_boxed_segment(rng, i);
        const auto& [a, b, r, s, box] = g;
        const int w = box.hi.x - box.lo.x + 1, h = box.hi.y - box.lo.y + 1;
        if (w <= 0 || h <= 0) continue;
        Rule32 rule = rule32_setup(a, b, 0u, 0u, r, s);
        const int lead = rule32_lead_rows(rule);
        std::vector<int> first(size_t(w), -1);
        const auto hits = pixel_hits(rule, g);
        for (int x = 0; x < w; ++x)
            for (int y = h - 1; y >= 0; --y)
                if (hits[size_t(x)][size_t(y)]) first[size_t(x)] = y;
        for (int x = 0; x + 1 < w; ++x) {
            ++columns;
            const int j0 = rule32_lead_start(first[size_t(x)], lead, h);
            bounded += j0 > 0;
            skipped_rows += size_t(j0);
            if (first[size_t(x) + 1] >= 0 && first[size_t(x) + 1] < j0 && ++violations <= 5)
                ADD_FAILURE() << "a " << a.x << "," << a.y << " b " << b.x << "," << b.y << " r " << r << " column " << x
                              << ": first hit " << first[size_t(x)] << ", next column's " << first[size_t(x) + 1]
                              << ", its start " << j0 << " (lead " << lead << ", e " << rule.e.x << "," << rule.e.y << ")";
        }
    }
    EXPECT_EQ(violations, 0u);
    EXPECT_GT(bounded, columns / 10) << "the bound must skip rows";
    std::printf("lead rows: %zu of %zu columns start below the box's top, %.2f rows skipped a column\n", bounded, columns,
                double(skipped_rows) / double(columns));
}

// Column exit 3's exact spans (rule32_spans, rule32_span_rows): stepped from column to column
// without a division, each column's rows [first, last] are exactly the rows the rule hits,
// on hair-like, long and thick random segments in clipped boxes.
TEST(RasterRule32, SpanRowsAreExactlyEachColumnsHits) {
    std::mt19937 rng(17);
    size_t columns = 0, hit_columns = 0, hits = 0, wrong = 0;
    for (int i = 0; i < 20000; ++i) {
        const BoxedSegment g = random_boxed_segment(rng, i);
        const auto& [a, b, r, s, box] = g;
        const int w = box.hi.x - box.lo.x + 1, h = box.hi.y - box.lo.y + 1;
        if (w <= 0 || h <= 0) continue;
        Rule32 rule = rule32_setup(a, b, 0u, 0u, r, s);
        const auto pixels = pixel_hits(rule, g);
        Edge32 col = rule32_at(rule, a, box.lo.x, box.lo.y);
        Spans32 spans = rule32_spans(rule, col);
        for (int x = 0; x < w; ++x, col = rule32_step_x(rule, col), spans = rule32_spans_step(spans)) {
            ++columns;
            const glm::ivec2 rows = rule32_span_rows(spans, rule, col, h);
            size_t in_column = 0;
            for (int y = 0; y < h; ++y) {
                const bool hit = pixels[size_t(x)][size_t(y)];
                in_column += hit;
                if (hit != (y >= rows.x && y <= rows.y) && ++wrong <= 5)
                    ADD_FAILURE() << "a " << a.x << "," << a.y << " b " << b.x << "," << b.y << " r " << r << " s " << s
                                  << " column " << x << " row " << y << ": hit " << hit << ", span " << rows.x << ".."
                                  << rows.y;
            }
            hits += in_column;
            hit_columns += in_column > 0;
        }
    }
    EXPECT_EQ(wrong, 0u);
    EXPECT_GT(hits, 100000u);
    EXPECT_GT(hit_columns, columns / 3);
    EXPECT_LT(hit_columns, columns) << "columns without hits must occur";
}
