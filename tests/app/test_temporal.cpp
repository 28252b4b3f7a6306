// The temporal stability measure: a static sequence has zero flicker; a translated image
// with its exact motion vectors is fully compensated, while the raw difference is not.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/app/frame_outputs.h"

using namespace strandlab;

namespace {
FrameSample pattern(int w, int h, float shift) {
    FrameSample f;
    f.image = Image(w, h, 3);
    f.hair.assign(size_t(w) * h, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c)
                f.image.data[(size_t(y) * w + x) * 3 + c] = 0.5f + 0.4f * std::sin(0.3f * (x + 0.5f - shift)) * std::cos(0.2f * (y + 0.5f));
    return f;
}
}  // namespace

TEST(Temporal, StaticIsZeroAndMotionCompensates) {
    FrameSample a = pattern(64, 48, 0.f), b = pattern(64, 48, 0.f);
    EXPECT_EQ(temporal_difference(a, b).raw, 0.0);
    FrameSample c = pattern(64, 48, 2.5f);  // content moved 2.5 px to the right
    c.motion.assign(c.hair.size(), glm::vec2(2.5f, 0.f));
    c.motion_valid.assign(c.hair.size(), 1);
    TemporalPair t = temporal_difference(a, c);
    EXPECT_GT(t.raw, 0.02);
    EXPECT_GT(t.compensated_pixels, 2000u);
    EXPECT_LT(t.compensated, 0.1 * t.uncompensated);  // only bilinear resampling error remains
    c.motion.assign(c.hair.size(), glm::vec2(-2.5f, 0.f));  // wrong sign: no better than nothing
    EXPECT_GT(temporal_difference(a, c).compensated, t.uncompensated);
}
