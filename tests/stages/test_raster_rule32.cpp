// The 32-bit incremental rule (shaders/shared/raster_rule32.h) is segment_pixel's rule of the
// segment (a, a + (e' << s)): every field of every sample equal, on random segments stepped
// over the rasterizer's box as the GPU steps them. For s = 0 (every segment shorter than
// about 1,700 px) that is segment_pixel itself, so swapping the rules changes no atlas bit.
#include <gtest/gtest.h>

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
