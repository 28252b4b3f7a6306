// The packed drawn-vertex entries (shaders/shared/drawn_vertex.h): a ClipVertex gives back
// exactly what the transform packed, over the whole range the transform can write, so the
// 12-byte cache changes no result of the 16-byte one.
#include <gtest/gtest.h>

#include <cstring>

#include "shared/gpu_types.h"

using namespace strandlab::shader;

static_assert(sizeof(ClipVertex) == 12 && sizeof(ShadedVertex) == 12);
static_assert(sizeof(ShadedVertex) == sizeof(glm::vec3));  // tests and the CPU twin read `shaded` as vec3
static_assert(GUARD_BAND < CLIP_BIAS && 2 * CLIP_BIAS <= (1 << 20));

TEST(DrawnVertex, ClipVertexRoundTripsEveryFieldExactly) {
    const int xs[] = {-GUARD_BAND, -GUARD_BAND + 1, -1, 0, 1, 12345, GUARD_BAND - 1, GUARD_BAND};
    const float radii[] = {0.f, 1e-30f, 0.37f, 3.5f, 1e20f};
    size_t n = 0;
    for (int x : xs)
        for (int y : xs)
            for (uint32_t valid = 0; valid < 2; ++valid)
                for (uint32_t d16 = 0; d16 < 65536; d16 += (x == 0 && y == 0) ? 1 : 4093) {
                    for (float r : radii) {
                        int rb;
                        std::memcpy(&rb, &r, 4);
                        const glm::ivec4 d(x, y, int(d16 | (valid << 16)), rb);
                        ASSERT_EQ(clip_data(pack_clip(d)), d) << x << " " << y << " " << d16 << " " << valid << " " << r;
                        ++n;
                    }
                }
    EXPECT_GT(n, 65536u * 2);  // every depth at the centre, valid or not
}

TEST(DrawnVertex, FieldsDoNotBleedIntoEachOther) {
    // All ones in one field, zeros in the others: nothing else changes.
    const glm::ivec4 depth(-GUARD_BAND, -GUARD_BAND, 0x1FFFF, 0), xy(GUARD_BAND, GUARD_BAND, 0, 0);
    EXPECT_EQ(clip_data(pack_clip(depth)), depth);
    EXPECT_EQ(clip_data(pack_clip(xy)), xy);
    EXPECT_EQ(clip_data(pack_clip(glm::ivec4(0, 0, 0, -1))), glm::ivec4(0, 0, 0, -1));
}

TEST(DrawnVertex, Rgb9e5KeepsEachChannelWithinHalfAUnitOfTheSharedExponent) {
    // Exact where the value is a 9-bit mantissa times a power of two.
    for (glm::vec3 c : {glm::vec3(0.f), glm::vec3(1.f, 0.5f, 0.25f), glm::vec3(65408.f, 0.f, 128.f), glm::vec3(3.f, 7.f, 511.f)})
        EXPECT_EQ(unpack_rgb9e5(pack_rgb9e5(c)), c) << c.x << " " << c.y << " " << c.z;
    EXPECT_EQ(unpack_rgb9e5(pack_rgb9e5(glm::vec3(-1.f, 2.f, -0.f))), glm::vec3(0.f, 2.f, 0.f));  // negatives clamp
    EXPECT_EQ(unpack_rgb9e5(pack_rgb9e5(glm::vec3(1e9f))), glm::vec3(65408.f));                   // so does the top
    // A channel far below the largest one is lost (a unit of 65408's exponent is 128).
    EXPECT_EQ(unpack_rgb9e5(pack_rgb9e5(glm::vec3(65408.f, 0.f, 1.f))), glm::vec3(65408.f, 0.f, 0.f));
    // Elsewhere every channel is within half a unit (2^(e - 24) / 2): within 2^-9 of the
    // largest channel, or 2^-25 below the smallest exponent, across radiances 1e-4 to 1e4.
    uint32_t h = 12345;
    auto next = [&] { h = h * 1664525u + 1013904223u; return float(h >> 8) / float(1u << 24); };
    for (int i = 0; i < 20000; ++i) {
        const float scale = std::pow(10.f, 8.f * next() - 4.f);
        const glm::vec3 c(next() * scale, next() * scale, next() * scale);
        const glm::vec3 d = unpack_rgb9e5(pack_rgb9e5(c));
        const float top = std::max({c.x, c.y, c.z});
        for (int k = 0; k < 3; ++k) ASSERT_LE(std::abs(d[k] - c[k]), std::max(top / 512.f, std::ldexp(1.f, -25))) << i << " " << k;
    }
}
