// Error metrics of a test image against a reference, per DESIGN.md, and heatmaps.
#include "methods/reference/metrics.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "methods/reference/flip.h"
#include "pipeline/core/error.h"

namespace strandlab {
namespace {

// relMSE's denominator offset keeps near-black reference pixels from dominating.
constexpr double kRelMseEps = 0.01;

void check_pair(const Image& test, const Image& ref, const std::string& test_name, const std::string& ref_name) {
    check_metric_image(test, test_name);
    check_metric_image(ref, ref_name);
    if (test.width != ref.width || test.height != ref.height)
        fail_file(test_name, "is {}x{} but the reference {} is {}x{}", test.width, test.height, ref_name, ref.width, ref.height);
}

// matplotlib's magma (van der Walt and Smith 2015), 17 samples at t = i/16 of the published
// 256-entry table; linear interpolation between them is visually indistinguishable.
constexpr std::array<std::array<float, 3>, 17> kMagma = {{
    {0.001462f, 0.000466f, 0.013866f}, {0.039608f, 0.031090f, 0.133515f}, {0.113094f, 0.065492f, 0.276784f},
    {0.211718f, 0.061992f, 0.418647f}, {0.316654f, 0.071690f, 0.485380f}, {0.414709f, 0.110431f, 0.504662f},
    {0.512831f, 0.148179f, 0.507648f}, {0.613617f, 0.181811f, 0.498536f}, {0.716387f, 0.214982f, 0.475290f},
    {0.816914f, 0.255895f, 0.436461f}, {0.904281f, 0.319610f, 0.388137f}, {0.960949f, 0.418323f, 0.359630f},
    {0.986700f, 0.535582f, 0.382210f}, {0.996096f, 0.653659f, 0.446213f}, {0.996898f, 0.769591f, 0.534892f},
    {0.992440f, 0.884330f, 0.640099f}, {0.987053f, 0.991438f, 0.749504f},
}};

}  // namespace

void check_metric_image(const Image& img, const std::string& name) {
    if (img.width <= 0 || img.height <= 0) fail_file(name, "empty image ({}x{})", img.width, img.height);
    if (img.channels < 3) fail_file(name, "has {} channels, RGB needed", img.channels);
    if (img.data.size() != img.pixel_count() * size_t(img.channels))
        fail_file(name, "image data holds {} floats, expected {}", img.data.size(), img.pixel_count() * img.channels);
    for (size_t i = 0; i < img.data.size(); ++i)
        if (!std::isfinite(img.data[i])) {
            const size_t p = i / size_t(img.channels);
            fail_file(name, "pixel ({}, {}) channel {} is {} (not finite)", p % size_t(img.width), p / size_t(img.width),
                      i % size_t(img.channels), img.data[i]);
        }
}

ImageMetrics compute_metrics(const Image& test, const Image& ref, const std::string& test_name, const std::string& ref_name,
                             FlipInput flip_input, bool with_flip) {
    check_pair(test, ref, test_name, ref_name);
    double se = 0, rel = 0, smape = 0;
    for (size_t p = 0; p < test.pixel_count(); ++p)
        for (int c = 0; c < 3; ++c) {
            const double x = test.data[p * size_t(test.channels) + c], r = ref.data[p * size_t(ref.channels) + c];
            const double d = x - r, denom = std::abs(x) + std::abs(r);
            se += d * d;
            rel += d * d / (r * r + kRelMseEps);
            if (denom > 0) smape += std::abs(d) / denom;
        }
    const double n = double(test.pixel_count()) * 3.0;
    ImageMetrics m;
    m.rmse = std::sqrt(se / n);
    m.relmse = rel / n;
    m.smape = smape / n;
    m.width = test.width;
    m.height = test.height;
    if (!with_flip) {
        m.flip_mean = -1;  // not computed
        return m;
    }
    const FlipResult flip = flip_input == FlipInput::srgb_ldr ? compute_flip_ldr(test, ref) : compute_flip(test, ref);
    m.flip_mean = flip.mean;
    m.flip_exposures = flip.exposures;
    return m;
}

Image per_pixel_relmse(const Image& test, const Image& ref, const std::string& test_name, const std::string& ref_name) {
    check_pair(test, ref, test_name, ref_name);
    Image out(test.width, test.height, 1);
    for (size_t p = 0; p < test.pixel_count(); ++p) {
        double s = 0;
        for (int c = 0; c < 3; ++c) {
            const double x = test.data[p * size_t(test.channels) + c], r = ref.data[p * size_t(ref.channels) + c];
            s += (x - r) * (x - r) / (r * r + kRelMseEps);
        }
        out.data[p] = float(s / 3.0);
    }
    return out;
}

Image make_error_heatmap(const Image& error, float max) {
    if (error.channels != 1) fail("error heatmap: a 1-channel error image is needed, got {} channels", error.channels);
    if (!(max > 0) || !std::isfinite(max)) fail("error heatmap: the scale maximum must be positive, got {}", max);
    Image out(error.width, error.height, 3);
    for (size_t p = 0; p < error.pixel_count(); ++p) {
        const float e = error.data[p];
        if (!std::isfinite(e)) fail("error heatmap: pixel ({}, {}) is {}", p % size_t(error.width), p / size_t(error.width), e);
        const float t = std::clamp(e / max, 0.f, 1.f) * float(kMagma.size() - 1);
        const size_t i = std::min(size_t(t), kMagma.size() - 2);
        const float f = t - float(i);
        for (int c = 0; c < 3; ++c) out.data[p * 3 + c] = kMagma[i][c] + f * (kMagma[i + 1][c] - kMagma[i][c]);
    }
    return out;
}

}  // namespace strandlab
