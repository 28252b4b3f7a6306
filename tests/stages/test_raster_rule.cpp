// The rasterizer's per-fragment rule (the 64-bit segment_pixel and the 32-bit incremental
// rule32) against coverage worked out here from the geometry of known segments: which pixels
// a segment covers, how much, and at what depth. The expected values use only this file's
// own double-precision geometry and integer arithmetic, never the shared raster headers.
//
// The rule, as specified (shaders/shared/raster_math.h): a pixel belongs to the segment [a, b)
// of half width w when the projection of its centre falls in [a, b) (half open) and its
// centre lies closer than w + 1/2 px to the line; its coverage is the overlap of [-1/2, 1/2]
// with [d - w, d + w] for centre distance d; its depth is da + (db - da) t rounded toward da.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "shared/raster_math.h"
#include "shared/raster_rule32.h"

using namespace strandlab::shader;

namespace {

constexpr int kOne = 16;  // fixed point: 1/16 px (SUBPIXEL_BITS), restated here on purpose

struct Expected {
    bool hit = false;
    double coverage = 0;
    uint32_t depth16 = 0;
    bool along = false;   // the centre projects into [a, b)
    double margin = 1e9;  // |distance - (w + 1/2)| of the centre, px
};

// The test's own model of a segment (endpoints in 1/16 px, half width in 1/256 px).
Expected analytic(int ax, int ay, int bx, int by, uint32_t da, uint32_t db, int r256, int px, int py) {
    Expected e;
    // Projection in exact integers: t = num / den of the way from a to b.
    int64_t qx = int64_t(px) * kOne + kOne / 2 - ax, qy = int64_t(py) * kOne + kOne / 2 - ay;
    int64_t num = qx * (bx - ax) + qy * (by - ay);
    int64_t den = int64_t(bx - ax) * (bx - ax) + int64_t(by - ay) * (by - ay);
    if (den == 0) return e;
    e.along = num >= 0 && num < den;
    double w = r256 / 256.0;
    double d = std::abs(double(qx) * (by - ay) - double(qy) * (bx - ax)) / std::sqrt(double(den)) / kOne;
    e.margin = std::abs(d - (w + 0.5));
    e.hit = e.along && d < w + 0.5;
    if (!e.hit) return e;
    e.coverage = std::clamp(std::min(0.5, d + w) - std::max(-0.5, d - w), 0.0, 1.0);
    int64_t step = int64_t(db > da ? db - da : da - db) * num / den;  // rounds toward da
    e.depth16 = uint32_t(db >= da ? da + step : da - step);
    return e;
}

struct Segment {
    int ax, ay, bx, by;
    uint32_t da, db;
    int r256;
};

using Samples = std::map<std::pair<int, int>, PixelSample>;

PixelSample at(const Samples& s, int x, int y) { return s.at({x, y}); }

// Every pixel of the box [lo, hi] by the 64-bit rule, one call per pixel.
Samples rule64(const Segment& s, glm::ivec2 lo, glm::ivec2 hi) {
    Samples out;
    glm::ivec2 a(s.ax, s.ay), b(s.bx, s.by);
    int64_t l2 = int64_t(s.bx - s.ax) * (s.bx - s.ax) + int64_t(s.by - s.ay) * (s.by - s.ay);
    int64_t len = int64_t(std::floor(std::sqrt(double(l2))));
    for (int x = lo.x; x <= hi.x; ++x)
        for (int y = lo.y; y <= hi.y; ++y) out[{x, y}] = segment_pixel(a, b, s.da, s.db, s.r256, len, x, y);
    return out;
}

// The same box by the 32-bit rule, stepped from its first pixel column by column as the
// rasterizer does.
Samples rule32(const Segment& s, glm::ivec2 lo, glm::ivec2 hi) {
    Samples out;
    glm::ivec2 a(s.ax, s.ay), b(s.bx, s.by);
    Rule32 rule = rule32_setup(a, b, s.da, s.db, s.r256);
    Edge32 col = rule32_at(rule, a, lo.x, lo.y);
    for (int x = lo.x; x <= hi.x; ++x, col = rule32_step_x(rule, col)) {
        Edge32 cur = col;
        for (int y = lo.y; y <= hi.y; ++y, cur = rule32_step_y(rule, cur)) out[{x, y}] = rule32_sample(rule, cur);
    }
    return out;
}

// The segment's pixel bounds grown by its half width and two pixels.
std::pair<glm::ivec2, glm::ivec2> box_of(const Segment& s) {
    int g = s.r256 / 256 + 2;
    glm::ivec2 lo(std::min(s.ax, s.bx) / kOne - g, std::min(s.ay, s.by) / kOne - g);
    glm::ivec2 hi(std::max(s.ax, s.bx) / kOne + g, std::max(s.ay, s.by) / kOne + g);
    return {lo, hi};
}

// The rule divides |cross| by floor(|b - a|) (in 1/16 px), overestimating a distance d by
// d (|b - a| / floor(|b - a|) - 1); coverage is held to the analytic value within that, and
// the segments keep their centres farther than that from the width's boundary.
double distance_error(const Segment& s, double d) {
    double len = std::hypot(double(s.bx - s.ax), double(s.by - s.ay));
    return len > 0 ? d * (len / std::floor(len) - 1) + 1e-6 : 0.0;
}

// Checks both rules against the analytic model on the box; returns the pixels hit.
int check(const Segment& s, glm::ivec2 lo, glm::ivec2 hi, const char* what) {
    int hits = 0;
    for (auto* rule : {&rule64, &rule32}) {
        const char* name = rule == &rule64 ? "rule64" : "rule32";
        Samples got = (*rule)(s, lo, hi);
        hits = 0;
        for (auto& [pix, g] : got) {
            Expected e = analytic(s.ax, s.ay, s.bx, s.by, s.da, s.db, s.r256, pix.first, pix.second);
            // The premise: no centre is nearer the width's boundary than the rule's error.
            if (e.along)
                EXPECT_GT(e.margin, distance_error(s, 1.0 + s.r256 / 256.0))
                    << what << ": pixel " << pix.first << "," << pix.second << " is borderline";
            EXPECT_EQ(g.hit, e.hit) << what << " " << name << " pixel " << pix.first << "," << pix.second;
            if (!g.hit || !e.hit) continue;
            ++hits;
            EXPECT_NEAR(g.coverage, e.coverage, distance_error(s, 1.0)) << what << " " << name << " pixel " << pix.first
                                                                        << "," << pix.second;
            EXPECT_EQ(g.depth16, e.depth16) << what << " " << name << " pixel " << pix.first << "," << pix.second;
        }
    }
    return hits;
}

int check(const Segment& s, const char* what) {
    auto [lo, hi] = box_of(s);
    return check(s, lo, hi, what);
}

double coverage_sum(const Segment& s, bool use32) {
    auto [lo, hi] = box_of(s);
    double sum = 0;
    for (auto& [pix, g] : (use32 ? rule32 : rule64)(s, lo, hi)) sum += g.hit ? g.coverage : 0.0;
    return sum;
}

}  // namespace

TEST(RasterRule, HorizontalCoversItsRowHalfOpen) {
    // From the centre of pixel (2, 10) to the centre of (8, 10), a quarter pixel wide each side:
    // pixels 2..7 of row 10 (8 is the excluded end), each covered 2 * 1/4 = 1/2.
    Segment s{2 * kOne + 8, 10 * kOne + 8, 8 * kOne + 8, 10 * kOne + 8, 1000, 2000, 64};
    EXPECT_EQ(check(s, "horizontal"), 6);
    for (auto* rule : {&rule64, &rule32}) {
        auto [lo, hi] = box_of(s);
        Samples got = (*rule)(s, lo, hi);
        for (int x = 2; x <= 7; ++x) {
            EXPECT_TRUE(at(got, x, 10).hit) << x;
            EXPECT_FLOAT_EQ(at(got, x, 10).coverage, 0.5f) << x;
            // t = (x - 2) / 6 of the way from depth 1000 to 2000, rounded down.
            EXPECT_EQ(at(got, x, 10).depth16, 1000u + uint32_t(1000 * (x - 2) / 6)) << x;
        }
        EXPECT_FALSE(at(got, 8, 10).hit);
        EXPECT_FALSE(at(got, 1, 10).hit);
        EXPECT_FALSE(at(got, 5, 9).hit);  // one pixel away: 1 >= 1/4 + 1/2
    }
}

TEST(RasterRule, ThickHorizontalIsStrictAtTheWidth) {
    // Half width 1.5 px: rows 9 and 11 (1 px away) are covered fully, rows 8 and 12 sit at
    // exactly 1.5 + 1/2 = 2 px and are out (strict). Depth falls from 3000 to 1000.
    Segment s{0 * kOne + 8, 10 * kOne + 8, 12 * kOne + 8, 10 * kOne + 8, 3000, 1000, 384};
    for (auto* rule : {&rule64, &rule32}) {
        auto [lo, hi] = box_of(s);
        Samples got = (*rule)(s, lo, hi);
        for (int x = 0; x < 12; ++x) {
            EXPECT_FLOAT_EQ(at(got, x, 10).coverage, 1.0f);
            EXPECT_FLOAT_EQ(at(got, x, 9).coverage, 1.0f);
            EXPECT_FLOAT_EQ(at(got, x, 11).coverage, 1.0f);
            EXPECT_FALSE(at(got, x, 8).hit);
            EXPECT_FALSE(at(got, x, 12).hit);
            EXPECT_EQ(at(got, x, 10).depth16, 3000u - uint32_t(2000 * x / 12));
        }
    }
}

TEST(RasterRule, DiagonalCoversTheDiagonalAndItsNeighbours) {
    // 45 degrees from the centre of (2, 2) to the centre of (12, 12), half width 1/4: pixel
    // (i, j) projects to t = (i + j - 4) / 20 and lies |i - j| / sqrt 2 from the line, so the
    // diagonal (coverage 1/2) and its two neighbours (0.707 px < 0.75: coverage
    // 1/2 - (0.707 - 1/4)) are in for 4 <= i + j < 24: 10 on the diagonal (i = 2..11) and
    // 2 x 10 beside it (i + j odd, 5..23).
    Segment s{2 * kOne + 8, 2 * kOne + 8, 12 * kOne + 8, 12 * kOne + 8, 0, 65535, 64};
    EXPECT_EQ(check(s, "diagonal"), 10 + 2 * 10);
    double neighbour = 0.5 - (std::sqrt(0.5) - 0.25);
    for (auto* rule : {&rule64, &rule32}) {
        auto [lo, hi] = box_of(s);
        Samples got = (*rule)(s, lo, hi);
        EXPECT_NEAR(at(got, 5, 5).coverage, 0.5, 1e-3);
        EXPECT_NEAR(at(got, 5, 6).coverage, neighbour, 1e-3);
        EXPECT_FALSE(at(got, 5, 7).hit);
        EXPECT_FALSE(at(got, 12, 12).hit);
        EXPECT_TRUE(at(got, 11, 12).hit);
    }
}

TEST(RasterRule, CoverageSumsToTheArea) {
    // A long thin segment at a generic angle: summed coverage is its area, length * 2w, up to
    // the ends (the rule is conservative along the segment: whole pixels in or out).
    Segment s{3 * kOne + 5, 4 * kOne + 11, 43 * kOne + 2, 21 * kOne + 7, 100, 200, 40};
    double length = std::hypot((s.bx - s.ax) / double(kOne), (s.by - s.ay) / double(kOne));
    double area = length * 2 * s.r256 / 256.0;
    for (bool use32 : {false, true}) EXPECT_NEAR(coverage_sum(s, use32), area, 0.03 * area) << use32;
    auto [lo, hi] = box_of(s);
    int hits = 0;
    for (auto& [pix, g] : rule32(s, lo, hi)) {
        Expected e = analytic(s.ax, s.ay, s.bx, s.by, s.da, s.db, s.r256, pix.first, pix.second);
        if (e.along && e.margin < distance_error(s, 1.0)) continue;  // too near the width's boundary to call
        EXPECT_EQ(g.hit, e.hit) << pix.first << "," << pix.second;
        hits += g.hit;
    }
    EXPECT_GT(hits, 40);
}

TEST(RasterRule, SubPixelSegments) {
    // A quarter pixel long around the centre of (5, 7): that one pixel, covered 2w across
    // (the rule does not scale coverage by length).
    Segment in{5 * kOne + 4, 7 * kOne + 8, 5 * kOne + 12, 7 * kOne + 8, 500, 500, 32};
    EXPECT_EQ(check(in, "sub-pixel, on a centre"), 1);
    auto [lo, hi] = box_of(in);
    EXPECT_FLOAT_EQ(at(rule32(in, lo, hi), 5, 7).coverage, 0.25f);
    EXPECT_EQ(at(rule32(in, lo, hi), 5, 7).depth16, 500u);
    // Between two centres (x from 5.625 to 5.875): no centre projects into it, nothing drawn.
    Segment between{5 * kOne + 10, 7 * kOne + 8, 5 * kOne + 14, 7 * kOne + 8, 500, 600, 32};
    EXPECT_EQ(check(between, "sub-pixel, between centres"), 0);
    // One sixteenth of a pixel, vertical, through the centre of (3, 3).
    Segment tiny{3 * kOne + 8, 3 * kOne + 8, 3 * kOne + 8, 3 * kOne + 9, 10, 20, 64};
    EXPECT_EQ(check(tiny, "1/16 px"), 1);
}

TEST(RasterRule, ZeroLengthDrawsNothing) {
    for (int r256 : {0, 64, 1024}) {
        Segment s{6 * kOne + 8, 6 * kOne + 8, 6 * kOne + 8, 6 * kOne + 8, 100, 900, r256};
        EXPECT_EQ(check(s, "zero length"), 0) << r256;
    }
}

TEST(RasterRule, LongSegmentClippedToAWindow) {
    // 3,000 px horizontal, seen through a window far from its start (as the screen clips it):
    // rule32 shifts its edge functions (s > 0) to stay in 32 bits; with a length divisible by
    // 2^s it stays exact. Its end at x = 3000.75 keeps pixel 3000 (centre 3000.5) in.
    Segment s{0 * kOne + 8, 20 * kOne + 8, 3000 * kOne + 12, 20 * kOne + 8, 0, 60000, 64};
    EXPECT_GT(rule32_setup({s.ax, s.ay}, {s.bx, s.by}, s.da, s.db, s.r256).shift, 0);
    EXPECT_EQ(check(s, {1500, 15}, {1600, 25}, "long, middle"), 101);
    EXPECT_EQ(check(s, {2990, 15}, {3005, 25}, "long, far end"), 11);  // pixels 2990..3000
    EXPECT_EQ(check(s, {-3, 15}, {5, 25}, "long, start"), 6);          // pixels 0..5
}
