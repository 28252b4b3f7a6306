// Chiang, Bitterli, Tappan, Burley 2016, "A Practical and Controllable Hair and Fur Model
// for Production Path Tracing", with the longitudinal function of d'Eon, Francois, Hill,
// Letteri, Aubry 2011, "An Energy-Conserving Hair Reflectance Model".
//
// Everything is computed in double: at beta = 0.01 the longitudinal variance is ~5e-5 and
// the exponents of Mp reach ~2e4, where float loses the normalisation.
#include "methods/reference/hair_bsdf.h"

#include <algorithm>
#include <cmath>

namespace strandlab {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLn2 = 0.69314718055994530942;
constexpr int kPMax = 3;  // lobes 0..2 explicit, 3 = residual

double safe_sqrt(double x) { return std::sqrt(std::max(x, 0.0)); }
double clamp1(double x) { return std::clamp(x, -1.0, 1.0); }

// log I0(x): power series below 20 (all terms positive, no cancellation), else the
// asymptotic expansion e^x / sqrt(2 pi x) * (1 + 1/(8x) + 9/(2 (8x)^2) + 225/(6 (8x)^3)).
double log_i0(double x) {
    x = std::abs(x);
    if (x < 20.0) {
        const double q = 0.25 * x * x;
        double term = 1.0, sum = 1.0;
        for (int k = 1; k < 200; ++k) {
            term *= q / (double(k) * double(k));
            sum += term;
            if (term < 1e-17 * sum) break;
        }
        return std::log(sum);
    }
    const double t = 1.0 / (8.0 * x);
    return x - 0.5 * std::log(2.0 * kPi * x) + std::log1p(t * (1.0 + t * (4.5 + t * 37.5)));
}

// d'Eon 2011 longitudinal scattering, normalised so that its integral against
// cos(theta_i) d theta_i is 1:  csch(1/v)/(2v) exp(-sin_i sin_o / v) I0(cos_i cos_o / v).
// The whole product is formed in the log domain (log csch(y) = ln2 - y - log1p(-e^-2y)),
// which is the paper's stable low-variance form and stays exact for large v too.
double mp(double cos_i, double cos_o, double sin_i, double sin_o, double v) {
    const double inv_v = 1.0 / v;
    const double a = cos_i * cos_o * inv_v;
    const double b = sin_i * sin_o * inv_v;
    const double log_csch = kLn2 - inv_v - std::log1p(-std::exp(-2.0 * inv_v));
    return std::exp(log_i0(a) - b + log_csch - std::log(2.0 * v));
}

// Logistic distribution of scale s, trimmed to [-pi, pi]. The normaliser
// CDF(pi) - CDF(-pi) equals tanh(pi / (2 s)).
double logistic(double x, double s) {
    const double e = std::exp(-std::abs(x) / s);
    return e / (s * (1.0 + e) * (1.0 + e));
}
double logistic_cdf(double x, double s) { return 1.0 / (1.0 + std::exp(-x / s)); }
double trimmed_logistic(double x, double s) { return logistic(x, s) / std::tanh(kPi / (2.0 * s)); }
double sample_trimmed_logistic(double u, double s) {
    const double y = u * std::tanh(kPi / (2.0 * s)) + logistic_cdf(-kPi, s);
    if (!(y > 0.0)) return -kPi;
    if (!(y < 1.0)) return kPi;
    return std::clamp(s * std::log(y / (1.0 - y)), -kPi, kPi);
}

// Unpolarised Fresnel reflectance of a dielectric seen from outside.
double fresnel_dielectric(double cos_i, double eta) {
    cos_i = std::clamp(cos_i, 0.0, 1.0);
    const double sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    if (sin2_t >= 1.0) return 1.0;
    const double cos_t = safe_sqrt(1.0 - sin2_t);
    const double d_par = eta * cos_i + cos_t, d_perp = cos_i + eta * cos_t;
    if (d_par <= 0.0 || d_perp <= 0.0) return 1.0;
    const double r_par = (eta * cos_i - cos_t) / d_par;
    const double r_perp = (cos_i - eta * cos_t) / d_perp;
    return 0.5 * (r_par * r_par + r_perp * r_perp);
}

// Azimuthal offset of lobe p (Chiang 2016 / d'Eon 2011): Phi = 2 p gamma_t - 2 gamma_o + p pi.
double phi_of(int p, double gamma_o, double gamma_t) {
    return 2.0 * p * gamma_t - 2.0 * gamma_o + p * kPi;
}

double wrap_pi(double x) { return std::remainder(x, 2.0 * kPi); }

struct Angles {
    double sin_t, cos_t, phi;
};
Angles angles_of(const glm::vec3& w) {
    const double s = clamp1(w.x);
    return {s, safe_sqrt(1.0 - s * s), std::atan2(double(w.z), double(w.y))};
}

// Everything that depends only on wo: attenuations, lobe probabilities, tilted angles.
struct HairOutgoing {
    Angles o;
    glm::dvec3 ap[kPMax + 1];
    double ap_pdf[kPMax + 1];
    double gamma_t;
    double sin_op[kPMax + 1], cos_op[kPMax + 1];  // theta_o tilted per lobe (|cos|)
};

HairOutgoing outgoing(const HairBsdfParams& prm, double h, const double* sin2k,
                      const double* cos2k, const glm::vec3& wo) {
    HairOutgoing r;
    r.o = angles_of(wo);
    const double so = r.o.sin_t, co = r.o.cos_t;
    const double eta = std::max(double(prm.eta), 1e-3);

    // Attenuation Ap (Chiang eq. 3-5): Fresnel at the cylinder's incidence angle, the
    // refracted path length 2 cos(gamma_t) / cos(theta_t), the residual as a geometric sum.
    const double f = fresnel_dielectric(co * safe_sqrt(1.0 - h * h), eta);
    const double sin_tt = so / eta;
    const double cos_tt = std::max(safe_sqrt(1.0 - sin_tt * sin_tt), 1e-12);
    const double etap = safe_sqrt(eta * eta - so * so) / std::max(co, 1e-12);
    const double sin_gt = etap > 0.0 ? clamp1(h / etap) : 0.0;
    const double cos_gt = safe_sqrt(1.0 - sin_gt * sin_gt);
    r.gamma_t = std::asin(sin_gt);
    const glm::dvec3 sigma = glm::max(glm::dvec3(prm.sigma_a), glm::dvec3(0.0));
    const glm::dvec3 T = glm::exp(-sigma * (2.0 * cos_gt / cos_tt));
    r.ap[0] = glm::dvec3(f);
    r.ap[1] = (1.0 - f) * (1.0 - f) * T;
    r.ap[2] = r.ap[1] * f * T;
    r.ap[3] = r.ap[2] * f * T / glm::max(1.0 - f * T, glm::dvec3(1e-12));

    // Lobe probabilities proportional to the channel average of Ap.
    double sum = 0.0;
    for (int p = 0; p <= kPMax; ++p) {
        r.ap_pdf[p] = (r.ap[p].x + r.ap[p].y + r.ap[p].z) / 3.0;
        sum += r.ap_pdf[p];
    }
    for (int p = 0; p <= kPMax; ++p) r.ap_pdf[p] = sum > 0.0 ? r.ap_pdf[p] / sum : 0.25;

    // Cuticle tilt (Chiang sec. 4.1): R shifts by -2 alpha, TT by +alpha, TRT by +4 alpha
    // (in pbrt's sign convention); the residual is untilted.
    r.sin_op[0] = so * cos2k[1] - co * sin2k[1];
    r.cos_op[0] = co * cos2k[1] + so * sin2k[1];
    r.sin_op[1] = so * cos2k[0] + co * sin2k[0];
    r.cos_op[1] = co * cos2k[0] - so * sin2k[0];
    r.sin_op[2] = so * cos2k[2] + co * sin2k[2];
    r.cos_op[2] = co * cos2k[2] - so * sin2k[2];
    r.sin_op[3] = so;
    r.cos_op[3] = co;
    // A tilt past the pole flips the sign of cos; Mp is even in it (I0 is even).
    for (int p = 0; p <= kPMax; ++p) r.cos_op[p] = std::abs(r.cos_op[p]);
    return r;
}

}  // namespace

HairBsdf::HairBsdf(const HairBsdfParams& p, float h) : p_(p) {
    // Zero roughness has no finite lobe; below 1e-3 the lobes are narrower than a float
    // direction can resolve anyway.
    p_.beta_m = std::clamp(p.beta_m, 1e-3f, 1.f);
    p_.beta_n = std::clamp(p.beta_n, 1e-3f, 1.f);
    h_ = std::clamp(h, -1.f, 1.f);
    gamma_o_ = std::asin(h_);

    // Roughness to variance / logistic scale: Chiang 2016 eqs. 7 and 8.
    const double bm = p_.beta_m, bn = p_.beta_n;
    const double sm = 0.726 * bm + 0.812 * bm * bm + 3.7 * std::pow(bm, 20.0);
    v_[0] = float(sm * sm);
    v_[1] = 0.25f * v_[0];
    v_[2] = 4.f * v_[0];
    v_[3] = v_[2];
    s_ = float(std::sqrt(kPi / 8.0) * (0.265 * bn + 1.194 * bn * bn + 5.372 * std::pow(bn, 22.0)));

    const double alpha = double(p_.alpha_deg) * kPi / 180.0;
    for (int k = 0; k < 3; ++k) {
        sin2k_alpha_[k] = float(std::sin(alpha * double(1 << k)));
        cos2k_alpha_[k] = float(std::cos(alpha * double(1 << k)));
    }
}

namespace {

// Sum over lobes of Mp * weight_p * Np, with weight_p = Ap (eval) or the lobe pdf (pdf).
struct EvalPdf {
    glm::dvec3 f{0.0};
    double pdf = 0.0;
};

EvalPdf eval_pdf(const HairOutgoing& o, const glm::vec3& wi, const float* v, double s,
                 double gamma_o) {
    const Angles i = angles_of(wi);
    const double phi = i.phi - o.o.phi;
    EvalPdf r;
    for (int p = 0; p < kPMax; ++p) {
        const double m = mp(i.cos_t, o.cos_op[p], i.sin_t, o.sin_op[p], v[p]);
        const double n = trimmed_logistic(wrap_pi(phi - phi_of(p, gamma_o, o.gamma_t)), s);
        r.f += m * n * o.ap[p];
        r.pdf += m * n * o.ap_pdf[p];
    }
    const double m = mp(i.cos_t, o.cos_op[kPMax], i.sin_t, o.sin_op[kPMax], v[kPMax]);
    const double n = 1.0 / (2.0 * kPi);
    r.f += m * n * o.ap[kPMax];
    r.pdf += m * n * o.ap_pdf[kPMax];
    return r;
}

}  // namespace

glm::vec3 HairBsdf::eval(const glm::vec3& wo, const glm::vec3& wi) const {
    const double s2k[3] = {sin2k_alpha_[0], sin2k_alpha_[1], sin2k_alpha_[2]};
    const double c2k[3] = {cos2k_alpha_[0], cos2k_alpha_[1], cos2k_alpha_[2]};
    const HairOutgoing o = outgoing(p_, h_, s2k, c2k, wo);
    return glm::vec3(eval_pdf(o, wi, v_, s_, gamma_o_).f);
}

float HairBsdf::pdf(const glm::vec3& wo, const glm::vec3& wi) const {
    const double s2k[3] = {sin2k_alpha_[0], sin2k_alpha_[1], sin2k_alpha_[2]};
    const double c2k[3] = {cos2k_alpha_[0], cos2k_alpha_[1], cos2k_alpha_[2]};
    const HairOutgoing o = outgoing(p_, h_, s2k, c2k, wo);
    return float(eval_pdf(o, wi, v_, s_, gamma_o_).pdf);
}

HairBsdf::Sample HairBsdf::sample(const glm::vec3& wo, const glm::vec4& u) const {
    const double s2k[3] = {sin2k_alpha_[0], sin2k_alpha_[1], sin2k_alpha_[2]};
    const double c2k[3] = {cos2k_alpha_[0], cos2k_alpha_[1], cos2k_alpha_[2]};
    const HairOutgoing o = outgoing(p_, h_, s2k, c2k, wo);

    // Lobe by its share of Ap; round-off past the last non-empty lobe falls back to it.
    int p = -1;
    double ul = u.x;
    for (int k = 0; k <= kPMax; ++k) {
        if (o.ap_pdf[k] <= 0.0) continue;
        p = k;
        if (ul < o.ap_pdf[k]) break;
        ul -= o.ap_pdf[k];
    }
    if (p < 0) return {wo, glm::vec3(0.f), 0.f};

    // Mp by d'Eon 2011 (sec. 4.4): cos of the angle to the lobe axis is
    // 1 + v log(u + (1-u) e^{-2/v}), which is exact and stays finite for tiny v.
    const double v = v_[p];
    const double arg = double(u.y) + (1.0 - double(u.y)) * std::exp(-2.0 / v);
    const double cos_c = arg > 0.0 ? std::clamp(1.0 + v * std::log(arg), -1.0, 1.0) : -1.0;
    const double sin_c = safe_sqrt(1.0 - cos_c * cos_c);
    const double cos_az = std::cos(2.0 * kPi * double(u.z));
    const double sin_i = clamp1(-cos_c * o.sin_op[p] + sin_c * cos_az * o.cos_op[p]);
    const double cos_i = safe_sqrt(1.0 - sin_i * sin_i);

    // Np: the trimmed logistic around the lobe's offset, uniform for the residual.
    const double dphi = p < kPMax ? phi_of(p, gamma_o_, o.gamma_t) + sample_trimmed_logistic(u.w, s_)
                                  : 2.0 * kPi * double(u.w);
    const double phi_i = o.o.phi + dphi;
    const glm::vec3 wi(float(sin_i), float(cos_i * std::cos(phi_i)), float(cos_i * std::sin(phi_i)));

    const EvalPdf ep = eval_pdf(o, wi, v_, s_, gamma_o_);
    if (!(ep.pdf > 0.0) || !std::isfinite(ep.pdf)) return {wi, glm::vec3(0.f), 0.f};
    return {wi, glm::vec3(ep.f / ep.pdf), float(ep.pdf)};
}

glm::vec3 sigma_a_from_concentration(float eumelanin, float pheomelanin) {
    // Chiang 2016 eq. 6 (per unit fibre radius).
    return eumelanin * glm::vec3(0.419f, 0.697f, 1.37f) +
           pheomelanin * glm::vec3(0.187f, 0.4f, 1.05f);
}

glm::vec3 sigma_a_from_melanin(float melanin, float redness) {
    // Blender Cycles' Principled Hair mapping (intern/cycles/kernel/svm/closure.h, case
    // NODE_PRINCIPLED_HAIR_PIGMENT_CONCENTRATION): the perceptually linear 'Melanin' in
    // [0,1] becomes the concentration c = -ln(max(1 - melanin, 1e-4)), split by 'Melanin
    // Redness' into eumelanin c (1 - redness) and pheomelanin c redness. (Cycles then uses
    // its own RGB coefficients; we keep Chiang's eq. 6.)
    const float m = std::clamp(melanin, 0.f, 1.f);
    const float r = std::clamp(redness, 0.f, 1.f);
    const float c = -std::log(std::max(1.f - m, 1e-4f));
    return sigma_a_from_concentration(c * (1.f - r), c * r);
}

glm::vec3 sigma_a_from_reflectance(const glm::vec3& color, float beta_n) {
    // Chiang 2016 eq. 9. Colours are clamped to [1e-4, 1]: 0 would give infinite
    // absorption and above 1 the fit has no meaning.
    const double b = std::clamp(beta_n, 0.f, 1.f);
    const double denom =
        5.969 - 0.215 * b + 2.532 * b * b - 10.73 * std::pow(b, 3.0) +
        5.574 * std::pow(b, 4.0) + 0.245 * std::pow(b, 5.0);
    glm::vec3 r;
    for (int c = 0; c < 3; ++c) {
        const double x = std::log(std::clamp(double(color[c]), 1e-4, 1.0)) / denom;
        r[c] = float(x * x);
    }
    return r;
}

}  // namespace strandlab
