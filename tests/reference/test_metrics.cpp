#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include "methods/reference/merge.h"
#include "methods/reference/metrics.h"
#include "pipeline/core/error.h"
#include "pipeline/io/offline/exr_io.h"

using namespace strandlab;
namespace fs = std::filesystem;

namespace {
Image random_image(int w, int h, int c, unsigned seed, float lo = 0.f, float hi = 2.f) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(lo, hi);
    Image img(w, h, c);
    for (float& v : img.data) v = u(rng);
    return img;
}

// Expects an Error whose message starts with `prefix` (the offending file or image name).
template <typename F>
void expect_error_starting(const std::string& prefix, F&& f) {
    try {
        f();
        FAIL() << "no error, expected one about " << prefix;
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    }
}

// 2x2 image with the same value in R, G and B of each pixel.
Image grey2x2(float a, float b, float c, float d) {
    Image img(2, 2, 3);
    const float v[4] = {a, b, c, d};
    for (int p = 0; p < 4; ++p)
        for (int k = 0; k < 3; ++k) img.data[size_t(p) * 3 + k] = v[p];
    return img;
}

fs::path temp_file(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / "strandlab_test_metrics";  // file names differ per test
    fs::create_directories(dir);
    return dir / name;
}
}  // namespace

TEST(Metrics, IdenticalImagesHaveZeroError) {
    const Image a = random_image(16, 12, 3, 1);
    const ImageMetrics m = compute_metrics(a, a);
    EXPECT_EQ(m.rmse, 0.0);
    EXPECT_EQ(m.relmse, 0.0);
    EXPECT_EQ(m.smape, 0.0);
    EXPECT_EQ(m.flip_mean, 0.0);
    EXPECT_EQ(m.width, 16);
    EXPECT_EQ(m.height, 12);
}

TEST(Metrics, ConstantOffsetGivesRmseEqualToOffset) {
    const Image ref = random_image(9, 7, 3, 2);
    Image test = ref;
    for (float& v : test.data) v += 0.25f;
    EXPECT_NEAR(compute_metrics(test, ref).rmse, 0.25, 1e-6);
}

TEST(Metrics, HandComputed2x2) {
    const Image ref = grey2x2(0.f, 0.1f, 1.f, 2.f), test = grey2x2(0.1f, 0.1f, 0.5f, 3.f);
    const ImageMetrics m = compute_metrics(test, ref);
    // relMSE per pixel: 0.01/0.01 = 1, 0, 0.25/1.01, 1/4.01.
    EXPECT_NEAR(m.relmse, (1.0 + 0.0 + 0.25 / 1.01 + 1.0 / 4.01) / 4.0, 1e-6);
    // SMAPE per pixel: 0.1/0.1 = 1, 0, 0.5/1.5, 1/5.
    EXPECT_NEAR(m.smape, (1.0 + 0.0 + 1.0 / 3.0 + 0.2) / 4.0, 1e-6);
    EXPECT_NEAR(m.rmse, std::sqrt((0.01 + 0.0 + 0.25 + 1.0) / 4.0), 1e-6);

    const Image rel = per_pixel_relmse(test, ref);
    ASSERT_EQ(rel.channels, 1);
    EXPECT_NEAR(rel.at(0, 0, 0), 1.0, 1e-5);
    EXPECT_NEAR(rel.at(1, 0, 0), 0.0, 1e-7);
    EXPECT_NEAR(rel.at(0, 1, 0), 0.25 / 1.01, 1e-6);
    EXPECT_NEAR(rel.at(1, 1, 0), 1.0 / 4.01, 1e-6);
}

TEST(Metrics, SmapeIsAFractionAndZeroWhereBothAreZero) {
    const Image zero(4, 4, 3);
    EXPECT_EQ(compute_metrics(zero, zero).smape, 0.0);
    const Image ref = random_image(4, 4, 3, 3, 0.1f, 1.f);
    EXPECT_NEAR(compute_metrics(zero, ref).smape, 1.0, 1e-12);  // worst case: every value missing
    const ImageMetrics m = compute_metrics(random_image(4, 4, 3, 4), ref);
    EXPECT_GT(m.smape, 0.0);
    EXPECT_LT(m.smape, 1.0);
}

TEST(Metrics, AlphaIsIgnored) {
    Image ref = random_image(5, 5, 4, 5), test = ref;
    for (size_t p = 0; p < test.pixel_count(); ++p) test.data[p * 4 + 3] = 7.f;
    EXPECT_EQ(compute_metrics(test, ref).rmse, 0.0);
}

TEST(Metrics, BadInputsAreErrorsNamingTheImage) {
    const Image a = random_image(4, 4, 3, 6), b = random_image(4, 5, 3, 7);
    expect_error_starting("t.exr", [&] { compute_metrics(a, b, "t.exr", "r.exr"); });
    Image nan_ref = a;
    nan_ref.at(1, 2, 0) = std::nanf("");
    expect_error_starting("r.exr", [&] { compute_metrics(a, nan_ref, "t.exr", "r.exr"); });
    Image inf_test = a;
    inf_test.at(3, 3, 2) = std::numeric_limits<float>::infinity();
    expect_error_starting("t.exr", [&] { compute_metrics(inf_test, a, "t.exr", "r.exr"); });
    expect_error_starting("t.exr", [&] { compute_metrics(Image(4, 4, 1), Image(4, 4, 1), "t.exr", "r.exr"); });
    expect_error_starting("r.exr", [&] { per_pixel_relmse(a, nan_ref, "t.exr", "r.exr"); });
}

TEST(Heatmap, MagmaEndsAndMonotonicLightness) {
    Image err(11, 1, 1);
    for (int x = 0; x < 11; ++x) err.at(x, 0, 0) = 0.2f * x;  // 0 .. 2, scale max 1.6: the last three saturate
    const Image h = make_error_heatmap(err, 1.6f);
    ASSERT_EQ(h.channels, 3);
    EXPECT_NEAR(h.at(0, 0, 0), 0.001462f, 1e-6);  // magma(0): near black
    EXPECT_NEAR(h.at(0, 0, 2), 0.013866f, 1e-6);
    for (int x = 8; x < 11; ++x) {
        EXPECT_NEAR(h.at(x, 0, 0), 0.987053f, 1e-6);  // magma(1): pale yellow
        EXPECT_NEAR(h.at(x, 0, 1), 0.991438f, 1e-6);
    }
    float prev = -1.f;
    for (int x = 0; x <= 8; ++x) {
        const float luma = 0.2126f * h.at(x, 0, 0) + 0.7152f * h.at(x, 0, 1) + 0.0722f * h.at(x, 0, 2);
        EXPECT_GT(luma, prev);
        prev = luma;
        for (int c = 0; c < 3; ++c) {
            EXPECT_GE(h.at(x, 0, c), 0.f);
            EXPECT_LE(h.at(x, 0, c), 1.f);
        }
    }
    EXPECT_THROW(make_error_heatmap(Image(2, 2, 3), 1.f), Error);
    EXPECT_THROW(make_error_heatmap(err, 0.f), Error);
}

TEST(Merge, TwoBatchesEqualTheMeanOfAllSamples) {
    // Eight "one-sample images"; batch A holds the mean of the first 3, batch B of the last 5.
    std::vector<Image> samples;
    for (unsigned s = 0; s < 8; ++s) samples.push_back(random_image(6, 4, 3, 100 + s));
    auto mean_of = [&](size_t from, size_t to) {
        Image m(6, 4, 3);
        for (size_t k = 0; k < m.data.size(); ++k) {
            double s = 0;
            for (size_t i = from; i < to; ++i) s += samples[i].data[k];
            m.data[k] = float(s / double(to - from));
        }
        return m;
    };
    const Image all = mean_of(0, 8);
    const Image merged = merge_batches({{mean_of(0, 3), 3}, {mean_of(3, 8), 5}});
    ASSERT_EQ(merged.data.size(), all.data.size());
    for (size_t k = 0; k < all.data.size(); ++k) EXPECT_NEAR(merged.data[k], all.data[k], 1e-6 * std::abs(all.data[k]) + 1e-7);
    // Equal weights are not assumed: the unweighted mean of the two batches differs.
    const Image unweighted = merge_batches({{mean_of(0, 3), 1}, {mean_of(3, 8), 1}});
    double diff = 0;
    for (size_t k = 0; k < all.data.size(); ++k) diff += std::abs(unweighted.data[k] - all.data[k]);
    EXPECT_GT(diff, 1e-3);
}

TEST(Merge, BatchErrors) {
    const Image a(4, 4, 3), b(4, 3, 3), c(4, 4, 4);
    EXPECT_THROW(merge_batches({}), Error);
    expect_error_starting("b.exr", [&] { merge_batches({{a, 1}, {b, 1}}, {"a.exr", "b.exr"}); });
    expect_error_starting("b.exr", [&] { merge_batches({{a, 1}, {c, 1}}, {"a.exr", "b.exr"}); });
    expect_error_starting("a.exr", [&] { merge_batches({{a, 0}, {a, 1}}, {"a.exr", "b.exr"}); });
    Image nan = a;
    nan.data[5] = std::nanf("");
    expect_error_starting("b.exr", [&] { merge_batches({{a, 1}, {nan, 1}}, {"a.exr", "b.exr"}); });
}

TEST(Merge, ExrFilesAddUpAttributes) {
    const Image a = random_image(5, 3, 3, 11), b = random_image(5, 3, 3, 12);
    const fs::path fa = temp_file("a.exr"), fb = temp_file("b.exr"), out = temp_file("ab.exr");
    write_exr(fa, a, {{"spp", "16"}, {"seed", "1"}, {"time_s", "2.5"}, {"rays", "1000"}, {"scene_hash", "h1"}, {"host", "x"}});
    write_exr(fb, b, {{"spp", "48"}, {"seed", "2"}, {"time_s", "7.25"}, {"rays", "3000"}, {"scene_hash", "h1"}, {"host", "y"}});
    const ExrAttributes written = merge_exr_files({fa, fb}, out);
    ExrAttributes attrs;
    const Image m = read_exr(out, &attrs);
    EXPECT_EQ(attrs, written);
    EXPECT_EQ(attrs.at("spp"), "64");
    EXPECT_EQ(attrs.at("seeds"), "1,2");
    EXPECT_DOUBLE_EQ(std::stod(attrs.at("time_s")), 9.75);
    EXPECT_EQ(attrs.at("rays"), "4000");
    EXPECT_EQ(attrs.at("scene_hash"), "h1");  // agreed by all: kept
    EXPECT_EQ(attrs.count("host"), 0u);       // differs: dropped
    for (size_t k = 0; k < m.data.size(); ++k)
        EXPECT_NEAR(m.data[k], (16.0 * a.data[k] + 48.0 * b.data[k]) / 64.0, 1e-6 * std::abs(m.data[k]) + 1e-7);

    // A merged file merges again; its seeds count as already used.
    const fs::path fc = temp_file("c.exr"), abc = temp_file("abc.exr");
    write_exr(fc, a, {{"spp", "64"}, {"seed", "3"}, {"time_s", "1"}, {"rays", "5"}, {"scene_hash", "h1"}});
    EXPECT_EQ(merge_exr_files({out, fc}, abc).at("seeds"), "1,2,3");
    write_exr(fc, a, {{"spp", "64"}, {"seed", "2"}, {"scene_hash", "h1"}});
    expect_error_starting(fc.string(), [&] { merge_exr_files({out, fc}, abc); });  // seed 2 twice
}

TEST(Merge, ExrFileErrors) {
    const Image a = random_image(5, 3, 3, 13);
    const fs::path fa = temp_file("ea.exr"), fb = temp_file("eb.exr"), out = temp_file("eout.exr");
    fs::remove(out);
    write_exr(fa, a, {{"spp", "4"}, {"seed", "1"}});

    EXPECT_THROW(merge_exr_files({fa}, out), Error);  // fewer than 2

    write_exr(fb, a, {{"seed", "2"}});
    expect_error_starting(fb.string(), [&] { merge_exr_files({fa, fb}, out); });  // no spp

    write_exr(fb, a, {{"spp", "4x"}, {"seed", "2"}});
    expect_error_starting(fb.string(), [&] { merge_exr_files({fa, fb}, out); });  // spp not an integer

    write_exr(fb, a, {{"spp", "4"}, {"seed", "1"}});
    expect_error_starting(fb.string(), [&] { merge_exr_files({fa, fb}, out); });  // same seed

    write_exr(fb, random_image(5, 4, 3, 14), {{"spp", "4"}, {"seed", "2"}});
    expect_error_starting(fb.string(), [&] { merge_exr_files({fa, fb}, out); });  // size differs

    write_exr(fa, a, {{"spp", "4"}, {"seed", "1"}, {"scene_hash", "h1"}});
    write_exr(fb, a, {{"spp", "4"}, {"seed", "2"}, {"scene_hash", "h2"}});
    EXPECT_THROW(merge_exr_files({fa, fb}, out), Error);  // batches of different scenes

    expect_error_starting(fa.string(), [&] { merge_exr_files({fa, fa}, out); });  // same file twice
    EXPECT_FALSE(fs::exists(out));  // no partial output from any failure above
}
