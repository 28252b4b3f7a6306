#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "methods/reference/flip.h"
#include "pipeline/core/error.h"

using namespace strandlab;

namespace {
Image constant(int w, int h, float r, float g, float b) {
    Image img(w, h, 3);
    for (size_t p = 0; p < img.pixel_count(); ++p) {
        img.data[p * 3 + 0] = r;
        img.data[p * 3 + 1] = g;
        img.data[p * 3 + 2] = b;
    }
    return img;
}

Image random_image(int w, int h, unsigned seed, float lo, float hi) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(lo, hi);
    Image img(w, h, 3);
    for (float& v : img.data) v = u(rng);
    return img;
}

// Linear image with a vertical edge between a dark and a bright half at column `edge`.
Image edge_image(int w, int h, int edge) {
    Image img(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) img.at(x, y, c) = x < edge ? 0.02f : 2.f;
    return img;
}

void expect_in_unit_range(const FlipResult& r) {
    for (float v : r.map.data) {
        EXPECT_GE(v, 0.f);
        EXPECT_LE(v, 1.f);
    }
    EXPECT_GE(r.mean, 0.0);
    EXPECT_LE(r.mean, 1.0);
}
}  // namespace

TEST(Flip, DefaultObserverIs67PixelsPerDegree) {
    EXPECT_NEAR(flip_default_pixels_per_degree(), 67.02, 0.01);
}

TEST(Flip, IdenticalImagesGiveZeroEverywhere) {
    const Image a = random_image(40, 30, 1, 0.f, 3.f);
    const FlipResult r = compute_flip(a, a);
    ASSERT_EQ(r.map.width, 40);
    ASSERT_EQ(r.map.height, 30);
    ASSERT_EQ(r.map.channels, 1);
    for (float v : r.map.data) EXPECT_EQ(v, 0.f);
    EXPECT_EQ(r.mean, 0.0);
}

TEST(Flip, BlackVersusWhiteMatchesThePapersColorPipeline) {
    // Expected value from published CIELAB coordinates (D65) of sRGB green and blue, the
    // Hunt adjustment, HyAB, q_c = 0.7 and the p_c = 0.4 / p_t = 0.95 remapping.
    const double gl = 87.737, ga = -86.185, gb = 83.181, bl = 32.302, ba = 79.197, bb = -107.864;
    const double cmax = std::pow(std::abs(gl - bl) + std::hypot(0.01 * gl * ga - 0.01 * bl * ba, 0.01 * gl * gb - 0.01 * bl * bb), 0.7);
    const double e = std::pow(100.0, 0.7);  // black vs white: dL = 100, no chroma
    const double expected = 0.95 + (e - 0.4 * cmax) / (cmax - 0.4 * cmax) * 0.05;

    const float black[3] = {0, 0, 0}, white[3] = {1, 1, 1};
    EXPECT_NEAR(flip_uniform_color_error(black, white), expected, 2e-4);

    // Linear 1000 tonemaps to display white; uniform images have no features, so the map is
    // the colour error everywhere.
    const FlipResult r = compute_flip(constant(24, 24, 0, 0, 0), constant(24, 24, 1000, 1000, 1000));
    EXPECT_GT(r.mean, 0.9);
    EXPECT_NEAR(r.mean, expected, 2e-4);
    for (float v : r.map.data) EXPECT_NEAR(v, r.mean, 1e-5);
}

TEST(Flip, ColorDifferencesAreSymmetricAndOrdered) {
    const float grey[3] = {0.5f, 0.5f, 0.5f}, near_grey[3] = {0.52f, 0.5f, 0.5f}, red[3] = {1, 0, 0};
    EXPECT_DOUBLE_EQ(flip_uniform_color_error(grey, red), flip_uniform_color_error(red, grey));
    EXPECT_LT(flip_uniform_color_error(grey, near_grey), flip_uniform_color_error(grey, red));
    EXPECT_EQ(flip_uniform_color_error(grey, grey), 0.0);
    const float green[3] = {0, 1, 0}, blue[3] = {0, 0, 1};  // the defining maximum difference
    EXPECT_NEAR(flip_uniform_color_error(green, blue), 1.0, 1e-9);
}

TEST(Flip, ErrorGrowsWithNoiseAmplitude) {
    const Image ref = constant(48, 48, 0.3f, 0.25f, 0.2f);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    std::vector<float> noise(ref.data.size());
    for (float& n : noise) n = u(rng);
    double prev = 0;
    for (float amp : {0.005f, 0.02f, 0.05f, 0.1f, 0.18f}) {
        Image test = ref;
        for (size_t i = 0; i < test.data.size(); ++i) test.data[i] += amp * noise[i];
        const FlipResult r = compute_flip(test, ref);
        expect_in_unit_range(r);
        EXPECT_GT(r.mean, prev) << "amplitude " << amp;
        prev = r.mean;
    }
    EXPECT_GT(prev, 0.1);
}

TEST(Flip, ShiftedEdgeErrsOnTheEdgeOnly) {
    const FlipResult r = compute_flip(edge_image(64, 32, 34), edge_image(64, 32, 32));
    expect_in_unit_range(r);
    double on_edge = 0, far = 0;
    for (int y = 0; y < 32; ++y) {
        for (int x = 32; x < 34; ++x) on_edge = std::max(on_edge, double(r.map.at(x, y, 0)));
        for (int x : {0, 5, 10, 55, 63}) far = std::max(far, double(r.map.at(x, y, 0)));
    }
    EXPECT_GT(on_edge, 0.5);
    EXPECT_LT(far, 1e-6);  // beyond the filter radii both images are identical
    // Features amplify the error next to the edge: a pixel beside the moved edge, where the
    // colours agree before filtering, still errs.
    EXPECT_GT(r.map.at(31, 16, 0), 0.05f);
}

TEST(Flip, ValuesStayInUnitRange) {
    for (unsigned s = 0; s < 3; ++s) {
        const FlipResult r = compute_flip(random_image(32, 20, 10 + s, 0.f, 50.f), random_image(32, 20, 20 + s, 0.f, 0.5f));
        expect_in_unit_range(r);
        EXPECT_GT(r.mean, 0.0);
    }
}

TEST(Flip, BadInputsThrow) {
    EXPECT_THROW(compute_flip(Image(4, 4, 3), Image(4, 5, 3)), Error);
    EXPECT_THROW(compute_flip(Image(4, 4, 1), Image(4, 4, 1)), Error);
    Image nan(4, 4, 3);
    nan.data[3] = std::nanf("");
    EXPECT_THROW(compute_flip(nan, Image(4, 4, 3)), Error);
    EXPECT_THROW(compute_flip(Image(4, 4, 3), Image(4, 4, 3), 0.0), Error);
}
