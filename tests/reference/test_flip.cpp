#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "methods/reference/flip.h"
#include "pipeline/core/error.h"
#include "pipeline/io/offline/exr_io.h"

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"  // stb_image: static functions we do not call
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

using namespace strandlab;
namespace fs = std::filesystem;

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

// A 1-row image of grey pixels with the given values.
Image grey_row(const std::vector<float>& values) {
    Image img(int(values.size()), 1, 3);
    for (size_t i = 0; i < values.size(); ++i)
        for (int c = 0; c < 3; ++c) img.data[i * 3 + size_t(c)] = values[i];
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

// The ACES curve of NVIDIA's FLIP tool (Narkowicz's fit on 0.6 x), and the input it maps to
// 0.85, found by bisection (independent of the closed form in flip.cpp).
double aces(double x) {
    const double y = 0.6 * x;
    return (2.51 * y * y + 0.03 * y) / (2.43 * y * y + 0.59 * y + 0.14);
}
double aces_input_for_085() {
    double lo = 0.0, hi = 100.0;
    for (int i = 0; i < 200; ++i) (aces(0.5 * (lo + hi)) < 0.85 ? lo : hi) = 0.5 * (lo + hi);
    return 0.5 * (lo + hi);
}

// Colour error of black against a uniform grey of CIE lightness `L`, from published CIELAB
// coordinates (D65) of sRGB green and blue (c_max), HyAB, q_c = 0.7 and the p_c = 0.4 /
// p_t = 0.95 remapping.
double expected_black_vs_grey(double L) {
    const double gl = 87.737, ga = -86.185, gb = 83.181, bl = 32.302, ba = 79.197, bb = -107.864;
    const double cmax = std::pow(std::abs(gl - bl) + std::hypot(0.01 * gl * ga - 0.01 * bl * ba, 0.01 * gl * gb - 0.01 * bl * bb), 0.7);
    const double e = std::pow(L, 0.7);  // no chroma: HyAB is dL
    return e < 0.4 * cmax ? 0.95 / (0.4 * cmax) * e : 0.95 + (e - 0.4 * cmax) / (cmax - 0.4 * cmax) * 0.05;
}

// ---- NVIDIA's values for three render pairs of this project (tests/data/flip/README.md) ----

const fs::path kFlipData = fs::path(STRANDLAB_SOURCE_DIR) / "tests/data/flip";

struct NvidiaPair {
    int n;
    double ldr_mean, hdr_mean;     // NVIDIA's LDR-FLIP (PNGs) and HDR-FLIP (EXRs) means
    double start, stop;            // HDR exposures NVIDIA reports (4 decimals)
    int count;
};
const NvidiaPair kNvidiaPairs[] = {
    {1, 0.280245, 0.338510, 0.8450, 2.3470, 2},
    {2, 0.034865, 0.057022, 1.2746, 2.7172, 2},
    {3, 0.081365, 0.124766, 1.3558, 2.7794, 2},
};

std::string pair_file(int n, const std::string& what) { return (kFlipData / ("pair" + std::to_string(n) + "_" + what)).string(); }

// 8-bit PNG as floats value / 255, `channels` of them per pixel.
Image read_png(const std::string& file, int channels) {
    int w = 0, h = 0, n = 0;
    unsigned char* px = stbi_load(file.c_str(), &w, &h, &n, channels);
    if (!px) throw std::runtime_error("cannot read " + file);
    Image img(w, h, channels);
    for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = px[i] / 255.f;
    stbi_image_free(px);
    return img;
}

// Fraction of pixels of `ours` within 1/255 of NVIDIA's 8-bit map (map value = round(255 e),
// read here as value / 255), the fraction that rounds to the same 8-bit value as the tool's
// (round(255 e), as its PNG writer does), and the largest difference.
struct MapAgreement {
    double within = 0, same_8bit = 0, max_diff = 0;
};
MapAgreement compare_to_nvidia_map(const Image& ours, const std::string& map_file) {
    const Image nv = read_png(map_file, 1);
    EXPECT_EQ(nv.width, ours.width);
    EXPECT_EQ(nv.height, ours.height);
    if (nv.data.size() != ours.data.size()) return {};
    MapAgreement a;
    size_t ok = 0, same = 0;
    for (size_t i = 0; i < nv.data.size(); ++i) {
        const double d = std::abs(double(ours.data[i]) - double(nv.data[i]));
        a.max_diff = std::max(a.max_diff, d);
        if (d <= 1.0 / 255.0 + 1e-7) ++ok;  // 1e-7: the float value / 255 itself
        if (int(255.f * std::clamp(ours.data[i], 0.f, 1.f) + 0.5f) == int(255.f * nv.data[i] + 0.5f)) ++same;
    }
    a.within = double(ok) / double(nv.data.size());
    a.same_8bit = double(same) / double(nv.data.size());
    return a;
}

// NVIDIA's tool accumulates the mean in single precision, pixel by pixel in row-major order
// (FLIPPooling::pooling<float>). Our mean is accumulated in double, which differs from the
// tool's printed value by that rounding alone (measured 5e-6 to 4.5e-5 on these pairs, all
// within the 1e-4 asked); accumulating our map the tool's way reproduces its 6 decimals.
double float_accumulated_mean(const Image& map) {
    float sum = 0.f;
    for (float v : map.data) sum += v;
    return sum / float(map.data.size());
}

void PrintTo(const NvidiaPair& p, std::ostream* os) { *os << "pair" << p.n; }

class FlipNvidia : public ::testing::TestWithParam<NvidiaPair> {};

TEST_P(FlipNvidia, ExposureRangeMatchesNvidia) {
    const NvidiaPair& p = GetParam();
    const FlipExposureRange r = flip_exposure_range(read_exr(pair_file(p.n, "reference.exr")));
    EXPECT_NEAR(r.start, p.start, 1e-3);
    EXPECT_NEAR(r.stop, p.stop, 1e-3);
    EXPECT_EQ(r.count, p.count);
}

TEST_P(FlipNvidia, HdrFlipMatchesNvidia) {
    const NvidiaPair& p = GetParam();
    const FlipResult r = compute_flip(read_exr(pair_file(p.n, "test.exr")), read_exr(pair_file(p.n, "reference.exr")));
    EXPECT_NEAR(r.mean, p.hdr_mean, 1e-4);
    EXPECT_NEAR(r.exposures.start, p.start, 1e-3);
    EXPECT_NEAR(r.exposures.stop, p.stop, 1e-3);
    EXPECT_EQ(r.exposures.count, p.count);
    EXPECT_NEAR(float_accumulated_mean(r.map), p.hdr_mean, 2e-6);
    const MapAgreement a = compare_to_nvidia_map(r.map, (kFlipData / ("nvidia_hdrflip_pair" + std::to_string(p.n) + ".png")).string());
    EXPECT_GE(a.within, 0.999) << "largest difference " << a.max_diff;
    EXPECT_GE(a.same_8bit, 0.999);  // measured 99.988% to 99.995%
    RecordProperty("mean", std::to_string(r.mean));
    RecordProperty("within_1_255", std::to_string(a.within));
    RecordProperty("same_8bit", std::to_string(a.same_8bit));
}

TEST_P(FlipNvidia, LdrFlipMatchesNvidia) {
    const NvidiaPair& p = GetParam();
    const FlipResult r = compute_flip_ldr(read_png(pair_file(p.n, "test.png"), 3), read_png(pair_file(p.n, "reference.png"), 3));
    EXPECT_NEAR(r.mean, p.ldr_mean, 1e-4);
    EXPECT_EQ(r.exposures.count, 0);
    EXPECT_NEAR(float_accumulated_mean(r.map), p.ldr_mean, 2e-6);
    const MapAgreement a = compare_to_nvidia_map(r.map, (kFlipData / ("nvidia_ldrflip_pair" + std::to_string(p.n) + ".png")).string());
    EXPECT_GE(a.within, 0.999) << "largest difference " << a.max_diff;
    EXPECT_GE(a.same_8bit, 0.999);  // measured 99.988% to 99.995%
    RecordProperty("mean", std::to_string(r.mean));
    RecordProperty("within_1_255", std::to_string(a.within));
    RecordProperty("same_8bit", std::to_string(a.same_8bit));
}

INSTANTIATE_TEST_SUITE_P(Pairs, FlipNvidia, ::testing::ValuesIn(kNvidiaPairs),
                         [](const ::testing::TestParamInfo<NvidiaPair>& info) { return "pair" + std::to_string(info.param.n); });
}  // namespace

TEST(Flip, DefaultObserverIs67PixelsPerDegree) {
    EXPECT_NEAR(flip_default_pixels_per_degree(), 67.02, 0.01);
}

TEST(Flip, IdenticalImagesGiveZeroEverywhere) {
    const Image a = random_image(40, 30, 1, 0.f, 3.f);
    for (const FlipResult& r : {compute_flip(a, a), compute_flip_ldr(a, a)}) {
        ASSERT_EQ(r.map.width, 40);
        ASSERT_EQ(r.map.height, 30);
        ASSERT_EQ(r.map.channels, 1);
        for (float v : r.map.data) EXPECT_EQ(v, 0.f);
        EXPECT_EQ(r.mean, 0.0);
    }
}

TEST(Flip, BlackVersusWhiteMatchesThePapersColorPipeline) {
    const double expected = expected_black_vs_grey(100.0);  // white: L* = 100
    const float black[3] = {0, 0, 0}, white[3] = {1, 1, 1};
    EXPECT_GT(expected, 0.95);
    EXPECT_NEAR(flip_uniform_color_error(black, white), expected, 2e-4);

    // Uniform images have no features, so the map is the colour error everywhere.
    const FlipResult r = compute_flip_ldr(constant(24, 24, 0, 0, 0), constant(24, 24, 1, 1, 1));
    EXPECT_NEAR(r.mean, expected, 2e-4);
    for (float v : r.map.data) EXPECT_NEAR(v, r.mean, 1e-5);
}

TEST(Flip, HdrExposesTheReferenceMedianToTonemapped085) {
    // A uniform reference has median = max luminance, so both exposures map it to ACES 0.85,
    // a linear grey of L* = 116 cbrt(0.85) - 16, whatever its radiance; black stays black.
    const double expected = expected_black_vs_grey(116.0 * std::cbrt(0.85) - 16.0);
    EXPECT_LT(expected, expected_black_vs_grey(100.0) - 0.001);  // 10x the tolerance below: not white
    for (float radiance : {0.01f, 1.f, 1000.f}) {
        SCOPED_TRACE(radiance);
        const FlipResult r = compute_flip(constant(24, 24, 0, 0, 0), constant(24, 24, radiance, radiance, radiance));
        EXPECT_NEAR(r.mean, expected, 2e-4);
        for (float v : r.map.data) EXPECT_NEAR(v, r.mean, 1e-5);
        EXPECT_EQ(r.exposures.count, 2);
        EXPECT_NEAR(r.exposures.start, std::log2(aces_input_for_085() / radiance), 1e-6);
        EXPECT_DOUBLE_EQ(r.exposures.start, r.exposures.stop);
    }
}

TEST(Flip, ExposureRangeFromMaxAndMedianLuminance) {
    const double x85 = aces_input_for_085();
    // Sorted: 1, 1, 2, 3, 2^3.3: median (element n/2) 2, max 2^3.3; stop - start = 2.3 -> 3 exposures.
    const FlipExposureRange r = flip_exposure_range(grey_row({1.f, 3.f, 1.f, 2.f, std::exp2(3.3f)}));
    EXPECT_NEAR(r.start, std::log2(x85) - 3.3, 1e-6);
    EXPECT_NEAR(r.stop, std::log2(x85 / 2.0), 1e-6);
    EXPECT_EQ(r.count, 3);
    // Even count: element n/2 of the sorted values, the upper of the two middle ones.
    const FlipExposureRange even = flip_exposure_range(grey_row({8.f, 1.f, 4.f, 2.f}));
    EXPECT_NEAR(even.stop, std::log2(x85 / 4.0), 1e-6);
    EXPECT_NEAR(even.start, std::log2(x85 / 8.0), 1e-6);
    EXPECT_EQ(even.count, 2);  // max(2, ceil(1))
    // Luminance is 0.2126 R + 0.7152 G + 0.0722 B (alpha ignored).
    Image rgba(1, 1, 4);
    rgba.data = {1.f, 2.f, 4.f, 100.f};
    EXPECT_NEAR(flip_exposure_range(rgba).start, std::log2(x85 / (0.2126 + 2 * 0.7152 + 4 * 0.0722)), 1e-6);
    // Many stops: count = ceil(stop - start).
    EXPECT_EQ(flip_exposure_range(grey_row({1.f, 1.f, 1.f, 1000.f})).count, 10);  // log2(1000) = 9.97
}

TEST(Flip, ExposureRangeWithABlackMedianUsesThePositiveLuminances) {
    const double x85 = aces_input_for_085();
    const FlipExposureRange r = flip_exposure_range(grey_row({0.f, 0.f, 0.f, 0.f, 1.f, 4.f, 16.f}));
    EXPECT_NEAR(r.stop, std::log2(x85 / 4.0), 1e-6);  // element n/2 is 0; positives 1, 4, 16: median 4
    EXPECT_NEAR(r.start, std::log2(x85 / 16.0), 1e-6);
    const FlipExposureRange black = flip_exposure_range(grey_row({0.f, 0.f}));
    EXPECT_EQ(black.start, 0.0);
    EXPECT_EQ(black.stop, 0.0);
    EXPECT_EQ(black.count, 2);
    // And FLIP stays finite on such images.
    const FlipResult f = compute_flip(grey_row({0.f, 0.f, 0.f, 1.f, 4.f, 16.f}), grey_row({0.f, 0.f, 0.f, 1.f, 4.f, 8.f}));
    EXPECT_TRUE(std::isfinite(f.mean));
    EXPECT_GT(f.mean, 0.0);
}

TEST(Flip, BordersRepeatTheEdgePixels) {
    // NVIDIA's tool clamps filter coordinates to the image. Then extending both images by
    // copies of their edge pixels, further than any filter reaches (spatial radius 10,
    // feature radius 9 at 67 ppd), leaves the error of the original pixels unchanged; zero
    // or mirrored padding would not. (The NVIDIA pairs cannot tell: their borders agree.)
    const int m = 12;
    auto extend = [m](const Image& img) {
        Image out(img.width + 2 * m, img.height + 2 * m, 3);
        for (int y = 0; y < out.height; ++y)
            for (int x = 0; x < out.width; ++x)
                for (int c = 0; c < 3; ++c)
                    out.at(x, y, c) = img.at(std::clamp(x - m, 0, img.width - 1), std::clamp(y - m, 0, img.height - 1), c);
        return out;
    };
    const Image t = random_image(30, 20, 5, 0.f, 1.f), r = random_image(30, 20, 6, 0.f, 1.f);
    const FlipResult a = compute_flip_ldr(t, r), b = compute_flip_ldr(extend(t), extend(r));
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 30; ++x) ASSERT_NEAR(b.map.at(x + m, y + m, 0), a.map.at(x, y, 0), 1e-6) << x << ", " << y;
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
        const FlipResult l = compute_flip_ldr(random_image(32, 20, 30 + s, 0.f, 1.f), random_image(32, 20, 40 + s, 0.f, 1.f));
        expect_in_unit_range(l);
        EXPECT_GT(l.mean, 0.0);
    }
}

TEST(Flip, BadInputsThrow) {
    EXPECT_THROW(compute_flip(Image(4, 4, 3), Image(4, 5, 3)), Error);
    EXPECT_THROW(compute_flip(Image(4, 4, 1), Image(4, 4, 1)), Error);
    EXPECT_THROW(compute_flip_ldr(Image(4, 4, 1), Image(4, 4, 1)), Error);
    Image nan(4, 4, 3);
    nan.data[3] = std::nanf("");
    EXPECT_THROW(compute_flip(nan, Image(4, 4, 3)), Error);
    EXPECT_THROW(compute_flip(Image(4, 4, 3), nan), Error);
    EXPECT_THROW(compute_flip(Image(4, 4, 3), Image(4, 4, 3), 0.0), Error);
    EXPECT_THROW(flip_exposure_range(Image(4, 4, 1)), Error);
    EXPECT_THROW(flip_exposure_range(nan), Error);
}
