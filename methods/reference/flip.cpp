// LDR-FLIP from the paper (Andersson et al. 2020, HPG); section numbers refer to it.
// Pipeline per image pair: sRGB -> linear RGB -> XYZ -> YCxCz; CSF filtering per opponent
// channel (Sec. 3.1); back to linear RGB, clamp, L*a*b* with the Hunt adjustment, HyAB
// distance, power q_c and remapping (Sec. 3.2-3.3); edge and point detection on the
// achromatic channel (Sec. 3.4); final error = color_err^(1 - feature_err) (Sec. 3.5).
#include "methods/reference/flip.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/io/image_io.h"

namespace strandlab {
namespace {

constexpr double kPi = std::numbers::pi;
// Paper constants: color exponent q_c, feature exponent q_f, remapping knee p_c -> p_t,
// and the human edge detector's peak-to-trough width w (degrees).
constexpr double kQc = 0.7, kQf = 0.5, kPc = 0.4, kPt = 0.95, kEdgeWidthDeg = 0.082;

// CSFs as sums of two Gaussians, S(x) = a1 sqrt(pi/b1) exp(-pi^2 x^2/b1) + a2 sqrt(pi/b2)
// exp(-pi^2 x^2/b2) (x in degrees), constants from the paper's Table 1. The achromatic and
// red-green CSFs have a single term.
struct CsfTerm {
    double a, b;
};
struct Csf {
    CsfTerm t[2];
};
constexpr Csf kCsfAchromatic{{{1.0, 0.0047}, {0.0, 1e-5}}};
constexpr Csf kCsfRedGreen{{{1.0, 0.0053}, {0.0, 1e-5}}};
constexpr Csf kCsfBlueYellow{{{34.1, 0.04}, {13.5, 0.025}}};
constexpr double kCsfMaxB = 0.04;  // widest Gaussian: sets the common filter radius

// sRGB (D65) <-> CIE XYZ, IEC 61966-2-1 primaries (values as tabulated by B. Lindbloom).
constexpr double kRgbToXyz[3][3] = {{0.4124564, 0.3575761, 0.1804375},
                                    {0.2126729, 0.7151522, 0.0721750},
                                    {0.0193339, 0.1191920, 0.9503041}};
constexpr double kXyzToRgb[3][3] = {{3.2404542, -1.5371385, -0.4985314},
                                    {-0.9692660, 1.8760108, 0.0415560},
                                    {0.0556434, -0.2040259, 1.0572252}};
// Reference white = XYZ of linear RGB (1,1,1), so white has a* = b* = 0 exactly.
constexpr double kWhite[3] = {kRgbToXyz[0][0] + kRgbToXyz[0][1] + kRgbToXyz[0][2],
                              kRgbToXyz[1][0] + kRgbToXyz[1][1] + kRgbToXyz[1][2],
                              kRgbToXyz[2][0] + kRgbToXyz[2][1] + kRgbToXyz[2][2]};

struct Plane {
    int w = 0, h = 0;
    std::vector<float> v;
    Plane(int w_, int h_) : w(w_), h(h_), v(size_t(w_) * h_, 0.f) {}
    float& at(int x, int y) { return v[size_t(y) * w + x]; }
    float at(int x, int y) const { return v[size_t(y) * w + x]; }
};

double srgb_to_linear(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

void mat_mul(const double m[3][3], const double in[3], double out[3]) {
    for (int r = 0; r < 3; ++r) out[r] = m[r][0] * in[0] + m[r][1] * in[1] + m[r][2] * in[2];
}

// Correlates rows with kx and then columns with ky (both of odd length), clamping at the
// borders (the image is extended by its edge pixels, as the paper's reference does).
Plane filter_separable(const Plane& in, const std::vector<double>& kx, const std::vector<double>& ky) {
    const int rx = int(kx.size()) / 2, ry = int(ky.size()) / 2;
    Plane tmp(in.w, in.h), out(in.w, in.h);
    for (int y = 0; y < in.h; ++y)
        for (int x = 0; x < in.w; ++x) {
            double s = 0;
            for (int i = -rx; i <= rx; ++i) s += kx[size_t(i + rx)] * in.at(std::clamp(x + i, 0, in.w - 1), y);
            tmp.at(x, y) = float(s);
        }
    for (int y = 0; y < in.h; ++y)
        for (int x = 0; x < in.w; ++x) {
            double s = 0;
            for (int i = -ry; i <= ry; ++i) s += ky[size_t(i + ry)] * tmp.at(x, std::clamp(y + i, 0, in.h - 1));
            out.at(x, y) = float(s);
        }
    return out;
}

// Spatial CSF filter of one opponent channel (Sec. 3.1). Each Gaussian term is separable,
// so the 2D kernel (normalized to unit sum over the square [-r, r]^2) is applied as a
// weighted sum of separable passes.
Plane csf_filter(const Plane& in, const Csf& csf, double ppd) {
    const int r = int(std::ceil(3.0 * std::sqrt(kCsfMaxB / (2.0 * kPi * kPi)) * ppd));
    std::vector<std::vector<double>> g;
    std::vector<double> mass;  // each term's share of the 2D kernel sum
    double total = 0;
    for (const CsfTerm& t : csf.t) {
        if (t.a == 0.0) continue;
        std::vector<double> k(size_t(2 * r + 1));
        double sum = 0;
        for (int i = -r; i <= r; ++i) {
            const double x = i / ppd;
            k[size_t(i + r)] = std::exp(-kPi * kPi * x * x / t.b);
            sum += k[size_t(i + r)];
        }
        for (double& v : k) v /= sum;
        g.push_back(std::move(k));
        mass.push_back(t.a * std::sqrt(kPi / t.b) * sum * sum);
        total += mass.back();
    }
    Plane out(in.w, in.h);
    for (size_t t = 0; t < g.size(); ++t) {
        const Plane p = filter_separable(in, g[t], g[t]);
        const float wgt = float(mass[t] / total);
        for (size_t i = 0; i < out.v.size(); ++i) out.v[i] += wgt * p.v[i];
    }
    return out;
}

double lab_f(double t) {
    constexpr double d = 6.0 / 29.0;
    return t > d * d * d ? std::cbrt(t) : t / (3.0 * d * d) + 4.0 / 29.0;
}

// Linear RGB in [0,1] -> Hunt-adjusted L*a*b* (Sec. 3.2: a and b scaled by 0.01 L, which
// lowers chroma differences in dark regions where we see them less).
void linear_rgb_to_hunt_lab(const double rgb[3], double lab[3]) {
    double xyz[3];
    mat_mul(kRgbToXyz, rgb, xyz);
    const double fx = lab_f(xyz[0] / kWhite[0]), fy = lab_f(xyz[1] / kWhite[1]), fz = lab_f(xyz[2] / kWhite[2]);
    const double L = 116.0 * fy - 16.0;
    lab[0] = L;
    lab[1] = 0.01 * L * 500.0 * (fx - fy);
    lab[2] = 0.01 * L * 200.0 * (fy - fz);
}

// HyAB (Abasi et al. 2020): |dL| + Euclidean distance in (a, b).
double hyab(const double p[3], const double q[3]) {
    return std::abs(p[0] - q[0]) + std::hypot(p[1] - q[1], p[2] - q[2]);
}

// Largest exponentiated difference: Hunt-adjusted green vs blue (Sec. 3.3).
double color_max() {
    const double green[3] = {0, 1, 0}, blue[3] = {0, 0, 1};
    double lg[3], lb[3];
    linear_rgb_to_hunt_lab(green, lg);
    linear_rgb_to_hunt_lab(blue, lb);
    return std::pow(hyab(lg, lb), kQc);
}

// Maps exponentiated HyAB to [0,1]: [0, p_c c_max) linearly onto [0, p_t), the rest onto [p_t, 1].
double remap_color(double e, double cmax) {
    const double knee = kPc * cmax;
    return e < knee ? (kPt / knee) * e : kPt + (e - knee) / (cmax - knee) * (1.0 - kPt);
}

double color_error(const double lab_a[3], const double lab_b[3], double cmax) {
    return std::min(1.0, remap_color(std::pow(hyab(lab_a, lab_b), kQc), cmax));
}

struct Opponent {
    Plane y, cx, cz;  // YCxCz: 116 Y/Yn - 16, 500 (X/Xn - Y/Yn), 200 (Y/Yn - Z/Zn)
    Plane lum;        // Y/Yn in [0,1], the achromatic input of feature detection
};

Opponent to_opponent(const Image& srgb) {
    Opponent o{Plane(srgb.width, srgb.height), Plane(srgb.width, srgb.height), Plane(srgb.width, srgb.height),
               Plane(srgb.width, srgb.height)};
    for (int y = 0; y < srgb.height; ++y)
        for (int x = 0; x < srgb.width; ++x) {
            double rgb[3], xyz[3];
            for (int c = 0; c < 3; ++c) rgb[c] = srgb_to_linear(std::clamp(double(srgb.at(x, y, c)), 0.0, 1.0));
            mat_mul(kRgbToXyz, rgb, xyz);
            const double xn = xyz[0] / kWhite[0], yn = xyz[1] / kWhite[1], zn = xyz[2] / kWhite[2];
            o.y.at(x, y) = float(116.0 * yn - 16.0);
            o.cx.at(x, y) = float(500.0 * (xn - yn));
            o.cz.at(x, y) = float(200.0 * (yn - zn));
            o.lum.at(x, y) = float(yn);
        }
    return o;
}

// Filtered YCxCz -> linear RGB clamped to the unit cube -> Hunt-adjusted L*a*b*.
void opponent_to_hunt_lab(const Plane& y, const Plane& cx, const Plane& cz, int x, int row, double lab[3]) {
    const double yn = (y.at(x, row) + 16.0) / 116.0;
    const double xyz[3] = {(yn + cx.at(x, row) / 500.0) * kWhite[0], yn * kWhite[1], (yn - cz.at(x, row) / 200.0) * kWhite[2]};
    double rgb[3];
    mat_mul(kXyzToRgb, xyz, rgb);
    for (double& v : rgb) v = std::clamp(v, 0.0, 1.0);
    linear_rgb_to_hunt_lab(rgb, lab);
}

// 1D factors of the feature kernels (Sec. 3.4): Gaussian with sigma = w/2 * ppd, its first
// derivative (edges) and second derivative (points). Positive weights sum to 1, negative
// to -1; the 2D kernel is derivative(x) * gaussian(y), whose positive part then also sums to 1.
struct FeatureKernels {
    std::vector<double> gauss, edge, point;
};

FeatureKernels feature_kernels(double ppd) {
    const double sd = 0.5 * kEdgeWidthDeg * ppd;
    const int r = int(std::ceil(3.0 * sd));
    FeatureKernels k;
    for (int i = -r; i <= r; ++i) {
        const double g = std::exp(-double(i * i) / (2.0 * sd * sd));
        k.gauss.push_back(g);
        k.edge.push_back(-i * g);
        k.point.push_back((double(i * i) / (sd * sd) - 1.0) * g);
    }
    double gsum = 0;
    for (double v : k.gauss) gsum += v;
    for (double& v : k.gauss) v /= gsum;
    for (auto* d : {&k.edge, &k.point}) {
        double pos = 0, neg = 0;
        for (double v : *d) (v > 0 ? pos : neg) += v;
        for (double& v : *d) v = v > 0 ? v / pos : v / -neg;
    }
    return k;
}

// Magnitude of the (x, y) response of a feature detector at each pixel.
Plane feature_magnitude(const Plane& lum, const std::vector<double>& deriv, const std::vector<double>& gauss) {
    const Plane fx = filter_separable(lum, deriv, gauss), fy = filter_separable(lum, gauss, deriv);
    Plane m(lum.w, lum.h);
    for (size_t i = 0; i < m.v.size(); ++i) m.v[i] = std::hypot(fx.v[i], fy.v[i]);
    return m;
}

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

FlipResult compute_flip_ldr(const Image& test_srgb, const Image& reference_srgb, double ppd) {
    check_pair(test_srgb, reference_srgb, ppd);
    const int w = test_srgb.width, h = test_srgb.height;
    const Opponent t = to_opponent(test_srgb), r = to_opponent(reference_srgb);

    // Colour pipeline.
    const Plane ty = csf_filter(t.y, kCsfAchromatic, ppd), tcx = csf_filter(t.cx, kCsfRedGreen, ppd),
                tcz = csf_filter(t.cz, kCsfBlueYellow, ppd);
    const Plane ry = csf_filter(r.y, kCsfAchromatic, ppd), rcx = csf_filter(r.cx, kCsfRedGreen, ppd),
                rcz = csf_filter(r.cz, kCsfBlueYellow, ppd);
    const double cmax = color_max();

    // Feature pipeline, on the unfiltered achromatic channel.
    const FeatureKernels k = feature_kernels(ppd);
    const Plane te = feature_magnitude(t.lum, k.edge, k.gauss), re = feature_magnitude(r.lum, k.edge, k.gauss);
    const Plane tp = feature_magnitude(t.lum, k.point, k.gauss), rp = feature_magnitude(r.lum, k.point, k.gauss);

    FlipResult res;
    res.map = Image(w, h, 1);
    double sum = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double lt[3], lr[3];
            opponent_to_hunt_lab(ty, tcx, tcz, x, y, lt);
            opponent_to_hunt_lab(ry, rcx, rcz, x, y, lr);
            const double ec = color_error(lt, lr, cmax);
            const double df = std::max(std::abs(te.at(x, y) - re.at(x, y)), std::abs(tp.at(x, y) - rp.at(x, y)));
            const double ef = std::pow(std::min(1.0, df / std::numbers::sqrt2), kQf);
            // ec == 0 stays 0 even where ef reaches 1 (pow(0, 0) would give 1).
            const double e = ec > 0 ? std::clamp(std::pow(ec, 1.0 - ef), 0.0, 1.0) : 0.0;
            res.map.at(x, y, 0) = float(e);
            sum += e;
        }
    res.mean = sum / double(size_t(w) * h);
    return res;
}

FlipResult compute_flip(const Image& test, const Image& reference, double ppd) {
    check_pair(test, reference, ppd);
    auto tonemap = [](const Image& img) {
        Image out(img.width, img.height, 3);
        for (size_t p = 0; p < img.pixel_count(); ++p)
            for (int c = 0; c < 3; ++c) out.data[p * 3 + c] = tonemap_channel(img.data[p * size_t(img.channels) + c], 0.f);
        return out;
    };
    return compute_flip_ldr(tonemap(test), tonemap(reference), ppd);
}

}  // namespace strandlab
