// LDR-FLIP and HDR-FLIP as NVIDIA's reference tool computes them (NVlabs/flip v1.6, CPU
// version; see flip.h for the papers). Our own code; the constants and formulas below are
// those of the papers and of that implementation, which was read to settle the details the
// papers leave open (cited as "tool" below):
//  - colour transforms: sRGB curve (IEC 61966-2-1) -> linear RGB -> XYZ (D65; the tool's
//    matrices, from image-engineering.de's sRGB/XYZ technote) -> YCxCz, with the tool's white;
//  - CSF filters (LDR paper Sec. 3.1 and Table 1, and misc/separatedConvolutions.pdf of the
//    tool): one Gaussian for Y and Cx, a sum of two for Cz, all separable; radius
//    ceil(3 sqrt(b_max / (2 pi^2)) ppd) with b_max = 0.04, each 2D kernel normalized to unit
//    sum over its (2r+1)^2 square;
//  - filtered colours back to linear RGB, clamped to [0,1], L*a*b*, Hunt adjustment (a and b
//    times 0.01 L), HyAB, power q_c = 0.7, remapped with c_max (green vs blue), p_c = 0.4,
//    p_t = 0.95 (Sec. 3.2-3.3);
//  - features (Sec. 3.4) on the unfiltered Y/Yn: first and second derivatives of a Gaussian
//    with sigma = 0.5 w ppd, w = 0.082 deg, radius ceil(3 sigma), sampled at integer pixel
//    offsets; Gaussian normalized to unit sum, positive and negative derivative weights to +1
//    and -1; the 2D kernels are derivative(x) * Gaussian(y) and its transpose; feature error
//    (max(|d edge|, |d point|) / sqrt 2)^q_f, q_f = 0.5;
//  - final error = colour error ^ (1 - feature error) (Sec. 3.5);
//  - borders: every filter clamps coordinates to the image (edge pixels are repeated), as
//    the tool does;
//  - HDR-FLIP (HDR paper Sec. 4): exposures from the reference (flip.h), each exposure
//    multiplies by 2^e, applies the tool's ACES curve (Narkowicz's fit on 0.6 x), clamps to
//    [0,1] and treats the result as LINEAR RGB (no sRGB encoding), LDR-FLIP per exposure,
//    per-pixel maximum.
#include "methods/reference/flip.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "pipeline/core/error.h"

namespace strandlab {
namespace {

constexpr double kPi = std::numbers::pi;
// Paper constants: colour exponent q_c, feature exponent q_f, remapping knee p_c -> p_t,
// and the human edge detector's peak-to-trough width w (degrees).
constexpr double kQc = 0.7, kQf = 0.5, kPc = 0.4, kPt = 0.95, kEdgeWidthDeg = 0.082;

// CSFs as sums of two Gaussians, S(x) = a1 sqrt(pi/b1) exp(-pi^2 x^2/b1) + a2 sqrt(pi/b2)
// exp(-pi^2 x^2/b2) (x in degrees), constants from the LDR paper's Table 1. The achromatic
// and red-green CSFs have a single term.
struct CsfTerm {
    double a, b;
};
constexpr CsfTerm kCsfY{1.0, 0.0047}, kCsfCx{1.0, 0.0053}, kCsfCz1{34.1, 0.04}, kCsfCz2{13.5, 0.025};
constexpr double kCsfMaxB = 0.04;  // largest scale parameter: sets the common filter radius

// Linear sRGB (D65) <-> CIE XYZ as the tool has them: the forward matrix as exact fractions
// (image-engineering.de, "How to convert between sRGB and CIE XYZ"), the inverse rounded.
constexpr double kRgbToXyz[3][3] = {{10135552.0 / 24577794.0, 8788810.0 / 24577794.0, 4435075.0 / 24577794.0},
                                    {2613072.0 / 12288897.0, 8788810.0 / 12288897.0, 887015.0 / 12288897.0},
                                    {1425312.0 / 73733382.0, 8788810.0 / 73733382.0, 70074185.0 / 73733382.0}};
constexpr double kXyzToRgb[3][3] = {{3.241003275, -1.537398934, -0.498615861},
                                    {-0.969224334, 1.875930071, 0.041554224},
                                    {0.055639423, -0.204011202, 1.057148933}};
// Reference white (the XYZ of linear RGB (1,1,1)) and its inverse, as the tool tabulates them.
constexpr double kWhite[3] = {0.950428545, 1.0, 1.088900371};
constexpr double kInvWhite[3] = {1.052156925, 1.0, 0.918357670};

// The tool's ACES tone mapper: Narkowicz's 2015 fit (2.51 x^2 + 0.03 x) / (2.43 x^2 + 0.59 x
// + 0.14) applied to 0.6 x (the 0.6 cancels the fit's built-in pre-exposure), written as
// (c0 x^2 + c1 x + c2) / (c3 x^2 + c4 x + c5).
constexpr double kAces[6] = {0.6 * 0.6 * 2.51, 0.6 * 0.03, 0.0, 0.6 * 0.6 * 2.43, 0.6 * 0.59, 0.14};
// HDR-FLIP's exposure range maps luminances to this tone-mapped value (HDR paper Sec. 4).
constexpr double kExposureTarget = 0.85;

struct Plane {
    int w = 0, h = 0;
    std::vector<float> v;
    Plane() = default;
    Plane(int w_, int h_) : w(w_), h(h_), v(size_t(w_) * h_, 0.f) {}
    float* row(int y) { return v.data() + size_t(y) * w; }
    const float* row(int y) const { return v.data() + size_t(y) * w; }
};

using Kernel = std::vector<float>;  // odd length, centred

// out(x, y) = sum_i k[i] in(clamp(x + i - r), y): the image extended by its edge pixels.
// `out` has in's size; `padded` is scratch.
void filter_rows(const Plane& in, const Kernel& k, Plane& out, std::vector<float>& padded) {
    const int r = int(k.size()) / 2, w = in.w;
    padded.resize(size_t(w + 2 * r));
    for (int y = 0; y < in.h; ++y) {
        const float* src = in.row(y);
        for (int j = 0; j < w + 2 * r; ++j) padded[size_t(j)] = src[std::clamp(j - r, 0, w - 1)];
        float* dst = out.row(y);
        for (int x = 0; x < w; ++x) dst[x] = k[0] * padded[size_t(x)];
        for (size_t i = 1; i < k.size(); ++i) {
            const float ki = k[i];
            const float* p = padded.data() + i;
            for (int x = 0; x < w; ++x) dst[x] += ki * p[x];
        }
    }
}

// out(x, y) (+)= scale * sum_j k[j] in(x, clamp(y + j - r)); adds to out if `accumulate`.
void filter_cols(const Plane& in, const Kernel& k, Plane& out, float scale = 1.f, bool accumulate = false) {
    const int r = int(k.size()) / 2, w = in.w;
    for (int y = 0; y < in.h; ++y) {
        float* dst = out.row(y);
        if (!accumulate) std::fill(dst, dst + w, 0.f);
        for (size_t j = 0; j < k.size(); ++j) {
            const float kj = scale * k[j];
            const float* src = in.row(std::clamp(y + int(j) - r, 0, in.h - 1));
            for (int x = 0; x < w; ++x) dst[x] += kj * src[x];
        }
    }
}

struct FlipKernels {
    Kernel y, cx, cz1, cz2;      // CSF Gaussians, each normalized to unit sum
    float cz1_weight = 0, cz2_weight = 0;  // the two Cz terms' shares of the 2D kernel
    Kernel gauss, edge, point;   // feature detection factors
};

FlipKernels make_kernels(double ppd) {
    FlipKernels k;
    // CSF filters. A term a sqrt(pi/b) exp(-pi^2 (x^2 + y^2) / b) is g(x) g(y) with g(x) =
    // exp(-pi^2 x^2 / b), so each term is separable; the sum of the two Cz terms, normalized
    // to unit sum over the square, is w1 g1(x) g1(y) + w2 g2(x) g2(y) with unit-sum g_i.
    const int r = int(std::ceil(3.0 * std::sqrt(kCsfMaxB / (2.0 * kPi * kPi)) * ppd));
    auto gaussian = [&](const CsfTerm& t, double* mass) {
        std::vector<double> g(size_t(2 * r + 1));
        double sum = 0;
        for (int i = -r; i <= r; ++i) {
            const double x = i / ppd;  // degrees
            g[size_t(i + r)] = std::exp(-kPi * kPi * x * x / t.b);
            sum += g[size_t(i + r)];
        }
        if (mass) *mass = t.a * std::sqrt(kPi / t.b) * sum * sum;  // sum of the unnormalized 2D term
        Kernel out(g.size());
        for (size_t i = 0; i < g.size(); ++i) out[i] = float(g[i] / sum);
        return out;
    };
    double m1 = 0, m2 = 0;
    k.y = gaussian(kCsfY, nullptr);
    k.cx = gaussian(kCsfCx, nullptr);
    k.cz1 = gaussian(kCsfCz1, &m1);
    k.cz2 = gaussian(kCsfCz2, &m2);
    k.cz1_weight = float(m1 / (m1 + m2));
    k.cz2_weight = float(m2 / (m1 + m2));

    // Feature filters.
    const double sd = 0.5 * kEdgeWidthDeg * ppd;
    const int fr = int(std::ceil(3.0 * sd));
    std::vector<double> g, d1, d2;
    for (int i = -fr; i <= fr; ++i) {
        const double gi = std::exp(-double(i) * i / (2.0 * sd * sd));
        g.push_back(gi);
        d1.push_back(-i * gi);
        d2.push_back((double(i) * i / (sd * sd) - 1.0) * gi);
    }
    double gsum = 0;
    for (double v : g) gsum += v;
    for (double v : g) k.gauss.push_back(float(v / gsum));
    for (auto [src, dst] : {std::pair{&d1, &k.edge}, std::pair{&d2, &k.point}}) {
        double pos = 0, neg = 0;
        for (double v : *src) (v > 0 ? pos : neg) += v;
        for (double v : *src) dst->push_back(float(v > 0 ? v / pos : v / -neg));
    }
    return k;
}

double srgb_to_linear(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

void mat_mul(const double m[3][3], const double in[3], double out[3]) {
    for (int r = 0; r < 3; ++r) out[r] = m[r][0] * in[0] + m[r][1] * in[1] + m[r][2] * in[2];
}

double lab_f(double t) {
    constexpr double d = 6.0 / 29.0;
    return t > d * d * d ? std::cbrt(t) : t / (3.0 * d * d) + 4.0 / 29.0;
}

// Linear RGB -> Hunt-adjusted L*a*b* (Sec. 3.2: a and b scaled by 0.01 L, which lowers
// chroma differences in dark regions where we see them less).
void linear_rgb_to_hunt_lab(const double rgb[3], double lab[3]) {
    double xyz[3];
    mat_mul(kRgbToXyz, rgb, xyz);
    const double fx = lab_f(xyz[0] * kInvWhite[0]), fy = lab_f(xyz[1] * kInvWhite[1]), fz = lab_f(xyz[2] * kInvWhite[2]);
    const double L = 116.0 * fy - 16.0;
    lab[0] = L;
    lab[1] = 0.01 * L * 500.0 * (fx - fy);
    lab[2] = 0.01 * L * 200.0 * (fy - fz);
}

// HyAB (Abasi et al. 2020): |dL| + Euclidean distance in (a, b).
double hyab(const double p[3], const double q[3]) { return std::abs(p[0] - q[0]) + std::hypot(p[1] - q[1], p[2] - q[2]); }

// Largest exponentiated difference: Hunt-adjusted green vs blue (Sec. 3.3).
double color_max() {
    const double green[3] = {0, 1, 0}, blue[3] = {0, 0, 1};
    double lg[3], lb[3];
    linear_rgb_to_hunt_lab(green, lg);
    linear_rgb_to_hunt_lab(blue, lb);
    return std::pow(hyab(lg, lb), kQc);
}

// Exponentiated HyAB remapped: [0, p_c c_max) linearly onto [0, p_t), the rest onto [p_t, 1]
// (values past c_max continue the upper line, as in the tool: no clamp).
double color_error(const double lab_a[3], const double lab_b[3], double cmax) {
    const double e = std::pow(hyab(lab_a, lab_b), kQc), knee = kPc * cmax;
    return e < knee ? (kPt / knee) * e : kPt + (e - knee) / (cmax - knee) * (1.0 - kPt);
}

// Interleaved linear RGB, 3 floats per pixel, in [0,1].
struct LinearRgb {
    int w = 0, h = 0;
    std::vector<float> rgb;
};

// What LDR-FLIP needs of one image: its CSF-filtered opponent channels (Sec. 3.1) and the
// magnitudes of its edge and point responses (Sec. 3.4).
struct Analysed {
    Plane y, cx, cz;    // filtered YCxCz
    Plane edge, point;  // feature magnitudes
};

// LDR-FLIP for images of one size, with its buffers allocated once (HDR-FLIP calls it per
// exposure).
class LdrFlip {
public:
    LdrFlip(int w, int h, double ppd)
        : k_(make_kernels(ppd)), y_(w, h), cx_(w, h), cz_(w, h), gray_(w, h), t0_(w, h), t1_(w, h), t2_(w, h), c0_(w, h),
          c1_(w, h), map_(w, h) {
        for (Analysed* a : {&test_, &ref_}) *a = {Plane(w, h), Plane(w, h), Plane(w, h), Plane(w, h), Plane(w, h)};
    }

    // Per-pixel LDR-FLIP of two linear RGB images in [0,1].
    const Plane& evaluate(const LinearRgb& test, const LinearRgb& ref) {
        analyse(test, test_);
        analyse(ref, ref_);
        const double cmax = color_max();
        for (size_t p = 0; p < map_.v.size(); ++p) {
            double lt[3], lr[3];
            hunt_lab(test_, p, lt);
            hunt_lab(ref_, p, lr);
            const double ec = color_error(lt, lr, cmax);
            const double df = std::max(std::abs(double(test_.edge.v[p]) - ref_.edge.v[p]), std::abs(double(test_.point.v[p]) - ref_.point.v[p]));
            const double ef = std::pow(df / std::numbers::sqrt2, kQf);
            // ec = 0 gives 0 (ef < 1 always: the normalized kernels bound df by sqrt 2).
            map_.v[p] = ec > 0 ? float(std::pow(ec, 1.0 - ef)) : 0.f;
        }
        return map_;
    }

private:
    void analyse(const LinearRgb& img, Analysed& out) {
        // Linear RGB -> XYZ -> YCxCz: 116 Y/Yn - 16, 500 (X/Xn - Y/Yn), 200 (Y/Yn - Z/Zn); and
        // Y/Yn, the achromatic input of feature detection.
        for (size_t p = 0; p < y_.v.size(); ++p) {
            const double rgb[3] = {img.rgb[p * 3], img.rgb[p * 3 + 1], img.rgb[p * 3 + 2]};
            double xyz[3];
            mat_mul(kRgbToXyz, rgb, xyz);
            const double xn = xyz[0] * kInvWhite[0], yn = xyz[1] * kInvWhite[1], zn = xyz[2] * kInvWhite[2];
            y_.v[p] = float(116.0 * yn - 16.0);
            cx_.v[p] = float(500.0 * (xn - yn));
            cz_.v[p] = float(200.0 * (yn - zn));
            gray_.v[p] = float(yn);
        }
        // CSF filters, separable: rows, then columns.
        filter_rows(y_, k_.y, t0_, padded_);
        filter_cols(t0_, k_.y, out.y);
        filter_rows(cx_, k_.cx, t0_, padded_);
        filter_cols(t0_, k_.cx, out.cx);
        filter_rows(cz_, k_.cz1, t0_, padded_);
        filter_cols(t0_, k_.cz1, out.cz, k_.cz1_weight);
        filter_rows(cz_, k_.cz2, t0_, padded_);
        filter_cols(t0_, k_.cz2, out.cz, k_.cz2_weight, true);
        // Features: x responses are derivative(x) * Gaussian(y), y responses the transpose.
        filter_rows(gray_, k_.gauss, t0_, padded_);
        filter_rows(gray_, k_.edge, t1_, padded_);
        filter_rows(gray_, k_.point, t2_, padded_);
        filter_cols(t1_, k_.gauss, c0_);
        filter_cols(t0_, k_.edge, c1_);
        for (size_t i = 0; i < c0_.v.size(); ++i) out.edge.v[i] = std::sqrt(c0_.v[i] * c0_.v[i] + c1_.v[i] * c1_.v[i]);
        filter_cols(t2_, k_.gauss, c0_);
        filter_cols(t0_, k_.point, c1_);
        for (size_t i = 0; i < c0_.v.size(); ++i) out.point.v[i] = std::sqrt(c0_.v[i] * c0_.v[i] + c1_.v[i] * c1_.v[i]);
    }

    // Filtered YCxCz -> linear RGB clamped to the unit cube -> Hunt-adjusted L*a*b*.
    static void hunt_lab(const Analysed& a, size_t p, double lab[3]) {
        const double yn = (a.y.v[p] + 16.0) / 116.0;
        const double xyz[3] = {(yn + a.cx.v[p] / 500.0) * kWhite[0], yn * kWhite[1], (yn - a.cz.v[p] / 200.0) * kWhite[2]};
        double rgb[3];
        mat_mul(kXyzToRgb, xyz, rgb);
        for (double& v : rgb) v = std::clamp(v, 0.0, 1.0);
        linear_rgb_to_hunt_lab(rgb, lab);
    }

    FlipKernels k_;
    Plane y_, cx_, cz_, gray_, t0_, t1_, t2_, c0_, c1_, map_;
    Analysed test_, ref_;
    std::vector<float> padded_;
};

void check_pair(const Image& test, const Image& ref, double ppd) {
    if (test.width != ref.width || test.height != ref.height)
        fail("FLIP: test image is {}x{} but reference is {}x{}", test.width, test.height, ref.width, ref.height);
    if (test.width <= 0 || test.height <= 0) fail("FLIP: empty image");
    if (test.channels < 3 || ref.channels < 3) fail("FLIP: RGB images needed (test has {} channels, reference {})", test.channels, ref.channels);
    if (!(ppd > 0) || !std::isfinite(ppd)) fail("FLIP: pixels per degree must be positive, got {}", ppd);
    for (const Image* img : {&test, &ref})
        for (float v : img->data)
            if (!std::isfinite(v)) fail("FLIP: {} image has a non-finite value ({})", img == &test ? "test" : "reference", v);
}

FlipResult to_result(const Plane& map) {
    FlipResult res;
    res.map = Image(map.w, map.h, 1);
    double sum = 0;
    for (size_t i = 0; i < map.v.size(); ++i) {
        res.map.data[i] = map.v[i];
        sum += map.v[i];
    }
    res.mean = sum / double(map.v.size());
    return res;
}

double aces(double x) {
    return (kAces[0] * x * x + kAces[1] * x + kAces[2]) / (kAces[3] * x * x + kAces[4] * x + kAces[5]);
}

// Exposed, tone-mapped and clamped linear RGB of one HDR image, into `out`.
void tonemap(const Image& img, double exposure, LinearRgb& out) {
    const double m = std::exp2(exposure);
    out.w = img.width;
    out.h = img.height;
    out.rgb.resize(img.pixel_count() * 3);
    for (size_t p = 0; p < img.pixel_count(); ++p)
        for (int c = 0; c < 3; ++c)
            out.rgb[p * 3 + size_t(c)] = float(std::clamp(aces(m * img.data[p * size_t(img.channels) + size_t(c)]), 0.0, 1.0));
}

}  // namespace

double flip_default_pixels_per_degree() { return 0.7 * (3840.0 / 0.7) * kPi / 180.0; }

double flip_uniform_color_error(const float srgb_a[3], const float srgb_b[3]) {
    double la[3], lb[3], ra[3], rb[3];
    for (int c = 0; c < 3; ++c) {
        ra[c] = srgb_to_linear(std::clamp(double(srgb_a[c]), 0.0, 1.0));
        rb[c] = srgb_to_linear(std::clamp(double(srgb_b[c]), 0.0, 1.0));
    }
    linear_rgb_to_hunt_lab(ra, la);
    linear_rgb_to_hunt_lab(rb, lb);
    return color_error(la, lb, color_max());
}

FlipExposureRange flip_exposure_range(const Image& reference) {
    // Input x85 with aces(x85) = 0.85: the larger root of (c0 - t c3) x^2 + (c1 - t c4) x +
    // (c2 - t c5) = 0.
    const double t = kExposureTarget, a = kAces[0] - t * kAces[3], b = kAces[1] - t * kAces[4], c = kAces[2] - t * kAces[5];
    const double x85 = (-b + std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);

    if (reference.channels < 3) fail("FLIP: RGB reference needed for the exposure range (it has {} channels)", reference.channels);
    std::vector<float> lum(reference.pixel_count());
    float ymax = -std::numeric_limits<float>::infinity();
    for (size_t p = 0; p < lum.size(); ++p) {
        const float* px = reference.data.data() + p * size_t(reference.channels);
        lum[p] = 0.2126f * px[0] + 0.7152f * px[1] + 0.0722f * px[2];
        if (!std::isfinite(lum[p])) fail("FLIP: reference pixel {} is not finite", p);
        ymax = std::max(ymax, lum[p]);
    }
    FlipExposureRange r;
    r.count = 2;
    if (lum.empty() || !(ymax > 0.f)) return r;  // black reference: both exposures 0
    auto median = [](std::vector<float>& v) {
        std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
        return v[v.size() / 2];
    };
    float ymedian = median(lum);
    if (!(ymedian > 0.f)) {  // our fallback (see flip.h): median of the positive luminances
        std::erase_if(lum, [](float y) { return !(y > 0.f); });
        ymedian = median(lum);
    }
    r.start = std::log2(x85 / ymax);
    r.stop = std::log2(x85 / ymedian);
    r.count = int(std::max(2.0, std::ceil(r.stop - r.start)));
    return r;
}

FlipResult compute_flip_ldr(const Image& test_srgb, const Image& reference_srgb, double ppd) {
    check_pair(test_srgb, reference_srgb, ppd);
    auto linearize = [](const Image& img) {
        LinearRgb out{img.width, img.height, std::vector<float>(img.pixel_count() * 3)};
        for (size_t p = 0; p < img.pixel_count(); ++p)
            for (int c = 0; c < 3; ++c)
                out.rgb[p * 3 + size_t(c)] = float(srgb_to_linear(std::clamp(double(img.data[p * size_t(img.channels) + size_t(c)]), 0.0, 1.0)));
        return out;
    };
    LdrFlip flip(test_srgb.width, test_srgb.height, ppd);
    return to_result(flip.evaluate(linearize(test_srgb), linearize(reference_srgb)));
}

FlipResult compute_flip(const Image& test, const Image& reference, double ppd) {
    check_pair(test, reference, ppd);
    const FlipExposureRange range = flip_exposure_range(reference);
    LdrFlip flip(test.width, test.height, ppd);
    LinearRgb t, r;
    Plane map(test.width, test.height);
    const double step = (range.stop - range.start) / double(range.count - 1);
    for (int i = 0; i < range.count; ++i) {
        const double exposure = range.start + i * step;
        tonemap(test, exposure, t);
        tonemap(reference, exposure, r);
        const Plane& e = flip.evaluate(t, r);
        for (size_t p = 0; p < map.v.size(); ++p) map.v[p] = std::max(map.v[p], e.v[p]);
    }
    FlipResult res = to_result(map);
    res.exposures = range;
    return res;
}

}  // namespace strandlab
