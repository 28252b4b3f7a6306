// Physics tests of the Chiang 2016 hair BSDF: energy conservation (white furnace), exact
// importance-sampling weights, agreement of sampled and uniform estimates, a chi-square
// test of sample() against pdf(), pdf normalisation, finite edge cases, the R lobe
// against Fresnel, cuticle tilt and lobe widths, and the absorption helpers.
#include "methods/reference/hair_bsdf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace strandlab {
namespace {

constexpr double kPi = 3.14159265358979323846;
const float kBetas[] = {0.1f, 0.3f, 0.5f, 0.7f, 0.9f};

struct Rng {
    std::mt19937_64 g;
    explicit Rng(uint64_t seed) : g(seed) {}
    float uniform() { return std::uniform_real_distribution<float>(0.f, 1.f)(g); }
    glm::vec4 u4() { return {uniform(), uniform(), uniform(), uniform()}; }
    glm::vec3 sphere() {
        const float z = 1.f - 2.f * uniform(), phi = float(2.0 * kPi) * uniform();
        const float r = std::sqrt(std::max(0.f, 1.f - z * z));
        return {z, r * std::cos(phi), r * std::sin(phi)};
    }
};

// Integral over the sphere by jittered stratified uniform sampling: n x n equal-area cells
// in (x = sin theta, phi). Uniform density, but resolves the narrow lobes at beta 0.1.
template <typename F>
glm::dvec3 sphere_integral(F&& f, int n, Rng& rng) {
    glm::dvec3 sum(0.0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double z = -1.0 + 2.0 * (i + rng.uniform()) / n;
            const double phi = 2.0 * kPi * (j + rng.uniform()) / n;
            const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
            sum += glm::dvec3(f(glm::vec3(float(z), float(r * std::cos(phi)), float(r * std::sin(phi)))));
        }
    return sum * (4.0 * kPi / (double(n) * n));
}

HairBsdfParams params(float bm, float bn, glm::vec3 sigma_a = glm::vec3(0.f), float alpha = 2.f) {
    HairBsdfParams p;
    p.beta_m = bm;
    p.beta_n = bn;
    p.alpha_deg = alpha;
    p.sigma_a = sigma_a;
    return p;
}

TEST(HairBsdf, WhiteFurnaceUniform) {
    Rng rng(1);
    for (float bm : kBetas)
        for (float bn : kBetas) {
            const glm::vec3 wo = rng.sphere();
            const float h = -1.f + 2.f * rng.uniform();
            const HairBsdf bsdf(params(bm, bn), h);
            const glm::dvec3 e = sphere_integral([&](const glm::vec3& wi) { return bsdf.eval(wo, wi); }, 300, rng);
            for (int c = 0; c < 3; ++c) {
                EXPECT_GE(e[c], 0.95) << "beta_m " << bm << " beta_n " << bn << " h " << h;
                EXPECT_LE(e[c], 1.05) << "beta_m " << bm << " beta_n " << bn << " h " << h;
            }
        }
}

TEST(HairBsdf, WhiteFurnaceImportance) {
    Rng rng(2);
    for (float bm : kBetas)
        for (float bn : kBetas) {
            const glm::vec3 wo = rng.sphere();
            const float h = -1.f + 2.f * rng.uniform();
            const HairBsdf bsdf(params(bm, bn), h);
            const int n = 20000;
            glm::dvec3 sum(0.0);
            for (int i = 0; i < n; ++i) sum += glm::dvec3(bsdf.sample(wo, rng.u4()).weight);
            for (int c = 0; c < 3; ++c) {
                EXPECT_GE(sum[c] / n, 0.99) << "beta_m " << bm << " beta_n " << bn;
                EXPECT_LE(sum[c] / n, 1.01) << "beta_m " << bm << " beta_n " << bn;
            }
        }
}

TEST(HairBsdf, SamplingWeightsAreOneWithoutAbsorption) {
    Rng rng(3);
    for (float bm : kBetas)
        for (float bn : kBetas)
            for (int i = 0; i < 400; ++i) {
                const glm::vec3 wo = rng.sphere();
                const HairBsdf bsdf(params(bm, bn), -1.f + 2.f * rng.uniform());
                const HairBsdf::Sample s = bsdf.sample(wo, rng.u4());
                ASSERT_GT(s.pdf, 0.f);
                EXPECT_NEAR(glm::length(s.wi), 1.f, 1e-4f);
                for (int c = 0; c < 3; ++c) ASSERT_NEAR(s.weight[c], 1.f, 1e-3f) << bm << " " << bn;
                // The returned pdf is the one pdf() gives for that direction.
                EXPECT_NEAR(s.pdf, bsdf.pdf(wo, s.wi), 1e-4f * std::max(1.f, s.pdf));
            }
}

TEST(HairBsdf, ImportanceAndUniformAgreeWithAbsorption) {
    Rng rng(4);
    const glm::vec3 sigmas[] = {glm::vec3(0.25f), glm::vec3(0.1f, 0.25f, 0.6f)};
    const float pairs[][2] = {{0.1f, 0.3f}, {0.3f, 0.1f}, {0.3f, 0.3f}, {0.5f, 0.7f}, {0.9f, 0.9f}};
    for (const glm::vec3& sigma : sigmas)
        for (const auto& b : pairs) {
            const glm::vec3 wo = rng.sphere();
            const HairBsdf bsdf(params(b[0], b[1], sigma), -1.f + 2.f * rng.uniform());
            const glm::dvec3 uni = sphere_integral([&](const glm::vec3& wi) { return bsdf.eval(wo, wi); }, 300, rng);
            glm::dvec3 is(0.0);
            const int n = 20000;
            for (int i = 0; i < n; ++i) is += glm::dvec3(bsdf.sample(wo, rng.u4()).weight);
            is /= double(n);
            for (int c = 0; c < 3; ++c) {
                EXPECT_GT(uni[c], 0.05);
                EXPECT_LT(uni[c], 0.999);  // absorption removes energy
                EXPECT_NEAR(is[c] / uni[c], 1.0, 0.05) << "beta " << b[0] << "," << b[1] << " ch " << c;
            }
        }
}

TEST(HairBsdf, PdfIntegratesToOne) {
    Rng rng(5);
    const float pairs[][2] = {{0.1f, 0.1f}, {0.1f, 0.9f}, {0.3f, 0.3f}, {0.9f, 0.1f}, {0.6f, 0.5f}};
    for (const auto& b : pairs) {
        const glm::vec3 wo = rng.sphere();
        const HairBsdf bsdf(params(b[0], b[1], glm::vec3(0.3f, 0.6f, 1.2f)), -1.f + 2.f * rng.uniform());
        const glm::dvec3 e = sphere_integral(
            [&](const glm::vec3& wi) { return glm::vec3(bsdf.pdf(wo, wi)); }, 300, rng);
        EXPECT_NEAR(e.x, 1.0, 0.02) << "beta " << b[0] << "," << b[1];
    }
}

// Regularised upper incomplete gamma Q(a, x): series for x < a + 1, Lentz continued
// fraction otherwise (Abramowitz & Stegun 6.5.29 and 6.5.31).
double gamma_q(double a, double x) {
    if (x <= 0.0) return 1.0;
    const double lg = std::lgamma(a);
    if (x < a + 1.0) {
        double term = 1.0 / a, sum = term;
        for (int n = 1; n < 1000 && term > sum * 1e-15; ++n) {
            term *= x / (a + n);
            sum += term;
        }
        return 1.0 - sum * std::exp(-x + a * std::log(x) - lg);
    }
    const double tiny = 1e-300;
    double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < 1000; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1.0 / d;
        const double del = d * c;
        h *= del;
        if (std::abs(del - 1.0) < 1e-15) break;
    }
    return std::exp(-x + a * std::log(x) - lg) * h;
}

TEST(HairBsdf, GammaQKnownValues) {
    // Chi-square survival function = Q(k/2, x/2): k = 2 gives exp(-x/2) exactly.
    EXPECT_NEAR(gamma_q(1.0, 1.5), std::exp(-1.5), 1e-12);
    EXPECT_NEAR(gamma_q(1.0, 0.3), std::exp(-0.3), 1e-12);
    // chi2(10 dof) at 23.209 is the 0.01 critical value.
    EXPECT_NEAR(gamma_q(5.0, 23.209 / 2.0), 0.01, 1e-4);
}

// Chi-square test of sample() against pdf() on a (theta, phi) grid of 10 x 20 cells.
constexpr int kNt = 10, kNp = 20;

int cell_of(const glm::vec3& w) {
    const double theta = std::asin(std::clamp(double(w.x), -1.0, 1.0));
    const double phi = std::atan2(double(w.z), double(w.y));
    const int ti = std::clamp(int((theta + kPi / 2) / kPi * kNt), 0, kNt - 1);
    const int pj = std::clamp(int((phi + kPi) / (2 * kPi) * kNp), 0, kNp - 1);
    return ti * kNp + pj;
}

std::vector<double> observed(const HairBsdf& bsdf, const glm::vec3& wo, int samples, Rng& rng) {
    std::vector<double> obs(kNt * kNp, 0.0);
    for (int i = 0; i < samples; ++i) {
        const HairBsdf::Sample s = bsdf.sample(wo, rng.u4());
        if (s.pdf > 0.f) obs[cell_of(s.wi)] += 1.0;
    }
    return obs;
}

// Expected counts: midpoint rule of pdf cos(theta) dtheta dphi on 12 x 12 points per cell.
std::vector<double> expected(const HairBsdf& bsdf, const glm::vec3& wo, int samples) {
    const int sub = 12;
    std::vector<double> e(kNt * kNp, 0.0);
    const double dt = kPi / (kNt * sub), dp = 2 * kPi / (kNp * sub);
    for (int ti = 0; ti < kNt * sub; ++ti) {
        const double theta = -kPi / 2 + (ti + 0.5) * dt;
        for (int pj = 0; pj < kNp * sub; ++pj) {
            const double phi = -kPi + (pj + 0.5) * dp;
            const glm::vec3 wi(float(std::sin(theta)), float(std::cos(theta) * std::cos(phi)),
                               float(std::cos(theta) * std::sin(phi)));
            e[(ti / sub) * kNp + pj / sub] += bsdf.pdf(wo, wi) * std::cos(theta) * dt * dp * samples;
        }
    }
    return e;
}

// Pearson statistic with cells of expected count below 5 pooled (as pbrt does: in order
// of increasing expectation until the pool reaches 5). Returns the p-value.
double chi2_pvalue(const std::vector<double>& obs, const std::vector<double>& expd) {
    std::vector<int> order(obs.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = int(i);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return expd[a] < expd[b]; });
    double pooled_e = 0.0, pooled_o = 0.0, chsq = 0.0;
    int cells = 0;
    auto add = [&](double o, double e) {
        chsq += (o - e) * (o - e) / e;
        ++cells;
    };
    for (int idx : order) {
        if (expd[idx] <= 0.0) {
            if (obs[idx] > 0.0) return 0.0;  // a sample where the pdf says none can be
            continue;
        }
        if (expd[idx] >= 5.0) {
            add(obs[idx], expd[idx]);
            continue;
        }
        pooled_e += expd[idx];
        pooled_o += obs[idx];
        if (pooled_e >= 5.0) {
            add(pooled_o, pooled_e);
            pooled_e = pooled_o = 0.0;
        }
    }
    if (pooled_e > 0.0) add(pooled_o, pooled_e);
    return gamma_q(0.5 * (cells - 1), 0.5 * chsq);
}

TEST(HairBsdf, ChiSquareSamplesMatchPdf) {
    struct Config {
        float bm, bn, h, alpha;
        glm::vec3 wo, sigma_a;
    };
    const Config configs[] = {
        {0.3f, 0.3f, 0.2f, 2.f, {0.3f, 0.8f, 0.5f}, glm::vec3(0.f)},
        {0.5f, 0.2f, -0.7f, 2.f, {-0.5f, 0.3f, -0.8f}, glm::vec3(0.2f, 0.5f, 1.f)},
        {0.8f, 0.6f, 0.9f, 5.f, {0.1f, -0.9f, 0.4f}, glm::vec3(1.f)},
        {0.25f, 0.5f, -0.1f, 0.f, {0.6f, 0.6f, 0.5f}, glm::vec3(0.05f)},
    };
    const int n = int(std::size(configs));
    // Sidak correction for running n tests at overall significance 0.01.
    const double alpha = 1.0 - std::pow(1.0 - 0.01, 1.0 / n);
    Rng rng(6);
    const int samples = 100000;
    for (const Config& c : configs) {
        const HairBsdf bsdf(params(c.bm, c.bn, c.sigma_a, c.alpha), c.h);
        const glm::vec3 wo = glm::normalize(c.wo);
        const double p = chi2_pvalue(observed(bsdf, wo, samples, rng), expected(bsdf, wo, samples));
        EXPECT_GT(p, alpha) << "beta " << c.bm << "," << c.bn << " h " << c.h;
    }
}

TEST(HairBsdf, ChiSquareDetectsAWrongPdf) {
    // The test above can fail: samples of one BSDF against the pdf of a slightly rougher
    // one (beta_m 0.3 vs 0.33) are rejected.
    const HairBsdf a(params(0.3f, 0.3f), 0.2f), b(params(0.33f, 0.3f), 0.2f);
    const glm::vec3 wo = glm::normalize(glm::vec3(0.3f, 0.8f, 0.5f));
    Rng rng(7);
    const int samples = 100000;
    EXPECT_LT(chi2_pvalue(observed(a, wo, samples, rng), expected(b, wo, samples)), 1e-6);
}

TEST(HairBsdf, EdgeCasesStayFinite) {
    Rng rng(8);
    const glm::vec3 wos[] = {{1.f, 0.f, 0.f}, {-1.f, 0.f, 0.f}, {0.f, 1.f, 0.f},
                             glm::normalize(glm::vec3(1.f, 1e-4f, 0.f)),
                             glm::normalize(glm::vec3(0.3f, -0.2f, 0.9f))};
    const glm::vec3 wis[] = {{1.f, 0.f, 0.f}, {-1.f, 0.f, 0.f}, {0.f, 0.f, 1.f},
                             glm::normalize(glm::vec3(0.99999f, 0.f, 0.0045f)),
                             glm::normalize(glm::vec3(-1.f, 1e-5f, 1e-5f)),
                             glm::normalize(glm::vec3(-0.3f, 0.2f, -0.9f))};
    const float hs[] = {-1.f, -0.999999f, 0.f, 0.999999f, 1.f};
    const float betas[] = {0.01f, 0.1f, 1.f};
    const float alphas[] = {0.f, 2.f, 10.f};
    const glm::vec3 sigmas[] = {glm::vec3(0.f), glm::vec3(1.f, 2.f, 3.f), glm::vec3(1e4f)};
    int count = 0;
    for (float bm : betas)
        for (float bn : betas)
            for (float al : alphas)
                for (const glm::vec3& sg : sigmas)
                    for (float h : hs) {
                        const HairBsdf bsdf(params(bm, bn, sg, al), h);
                        for (const glm::vec3& wo : wos) {
                            for (const glm::vec3& wi : wis) {
                                const glm::vec3 f = bsdf.eval(wo, wi);
                                const float pdf = bsdf.pdf(wo, wi);
                                ASSERT_TRUE(finite(f) && std::isfinite(pdf))
                                    << bm << " " << bn << " " << h << " " << al;
                                ASSERT_TRUE(f.x >= 0.f && f.y >= 0.f && f.z >= 0.f && pdf >= 0.f);
                            }
                            const glm::vec4 us[] = {glm::vec4(0.f), glm::vec4(0.99999994f), rng.u4(),
                                                    {0.5f, 0.f, 0.99999994f, 0.f}};
                            for (const glm::vec4& u : us) {
                                const HairBsdf::Sample s = bsdf.sample(wo, u);
                                ASSERT_TRUE(finite(s.wi) && finite(s.weight) && std::isfinite(s.pdf))
                                    << bm << " " << bn << " " << h << " " << al;
                                ASSERT_GE(s.pdf, 0.f);
                                ASSERT_TRUE(s.weight.x >= 0.f && s.weight.y >= 0.f && s.weight.z >= 0.f);
                                if (s.pdf > 0.f) {
                                    ASSERT_NEAR(glm::length(s.wi), 1.f, 1e-4f);
                                    ++count;
                                }
                            }
                        }
                    }
    EXPECT_GT(count, 0);
    // Lowest roughness, lossless: the sampled weights are still exactly one.
    const HairBsdf sharp(params(0.01f, 0.01f, glm::vec3(0.f), 0.f), 0.3f);
    for (int i = 0; i < 1000; ++i) {
        const HairBsdf::Sample s = sharp.sample(glm::normalize(glm::vec3(0.2f, 0.7f, 0.3f)), rng.u4());
        ASSERT_GT(s.pdf, 0.f);
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(s.weight[c], 1.f, 1e-3f);
    }
}

// Unpolarised dielectric Fresnel, written out independently of the BSDF.
double fresnel(double cos_i, double eta) {
    const double sin_t = std::sqrt(1.0 - cos_i * cos_i) / eta, cos_t = std::sqrt(1.0 - sin_t * sin_t);
    const double rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    const double rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

TEST(HairBsdf, ReflectionLobeCarriesFresnelEnergy) {
    // Huge absorption kills every transmitted lobe, so only R is left: its energy is the
    // Fresnel reflectance at the cylinder's incidence angle, cos = cos(theta_o) cos(gamma_o).
    Rng rng(9);
    const double f0 = std::pow((1.55 - 1.0) / (1.55 + 1.0), 2.0);
    struct Case {
        float h;
        glm::vec3 wo;
    };
    const Case cases[] = {{0.f, {0.f, 1.f, 0.f}}, {0.f, {0.2f, 0.9f, 0.3f}}, {0.3f, {0.1f, 0.5f, -0.8f}},
                          {-0.5f, {-0.3f, -0.6f, 0.7f}}};
    for (const Case& c : cases) {
        const glm::vec3 wo = glm::normalize(c.wo);
        const HairBsdf bsdf(params(0.3f, 0.3f, glm::vec3(1e4f)), c.h);
        const glm::dvec3 e = sphere_integral([&](const glm::vec3& wi) { return bsdf.eval(wo, wi); }, 200, rng);
        const double cos_i = std::sqrt(1.0 - wo.x * wo.x) * std::sqrt(1.0 - double(c.h) * c.h);
        const double fr = fresnel(cos_i, 1.55);
        EXPECT_GT(e.x, 0.0);
        EXPECT_NEAR(e.x, fr, 0.03 * fr) << "h " << c.h;
        EXPECT_NEAR(e.z, e.x, 1e-6);  // R is colourless
        // Near normal incidence the reflected energy stays at Fresnel's few percent.
        if (cos_i > 0.8) {
            EXPECT_LT(e.x, 1.03 * fresnel(0.8, 1.55));
            EXPECT_GT(e.x, 0.97 * f0);
        }
    }
}

// Longitudinal profile of eval at fixed phi, theta_i in [-0.6, 0.6]: peak and full width
// at half maximum.
struct Profile {
    double peak, fwhm;
};
Profile profile(const HairBsdf& bsdf, const glm::vec3& wo, double phi) {
    const int n = 4800;
    std::vector<double> f(n + 1);
    auto theta = [&](int i) { return -0.6 + i * (1.2 / n); };
    int best = 0;
    for (int i = 0; i <= n; ++i) {
        const double t = theta(i);
        const glm::vec3 wi(float(std::sin(t)), float(std::cos(t) * std::cos(phi)), float(std::cos(t) * std::sin(phi)));
        f[i] = bsdf.eval(wo, wi).x;
        if (f[i] > f[best]) best = i;
    }
    int lo = best, hi = best;
    while (lo > 0 && f[lo - 1] >= 0.5 * f[best]) --lo;
    while (hi < n && f[hi + 1] >= 0.5 * f[best]) ++hi;
    return {theta(best), theta(hi) - theta(lo)};
}

TEST(HairBsdf, CuticleTiltAndLobeWidths) {
    // Chiang 2016 sec. 4.1 (after Marschner 2003): R shifts by 2 alpha, TT by alpha the
    // other way; TT's variance is a quarter of R's, so its width is half. wo perpendicular
    // to the fibre, h = 0: R peaks at phi = 0, TT at phi = pi.
    const float alpha = 4.f;
    const double a = alpha * kPi / 180.0;
    const glm::vec3 wo(0.f, 1.f, 0.f);
    const HairBsdf r_only(params(0.1f, 0.1f, glm::vec3(1e4f), alpha), 0.f);
    const HairBsdf lossless(params(0.1f, 0.1f, glm::vec3(0.f), alpha), 0.f);
    const HairBsdf untilted(params(0.1f, 0.1f, glm::vec3(0.f), 0.f), 0.f);
    const Profile r = profile(r_only, wo, 0.0), tt = profile(lossless, wo, kPi);
    EXPECT_NEAR(std::abs(r.peak), 2 * a, 0.2 * a);
    EXPECT_NEAR(std::abs(tt.peak), a, 0.2 * a);
    EXPECT_LT(r.peak * tt.peak, 0.0);
    EXPECT_NEAR(profile(untilted, wo, kPi).peak, 0.0, 0.05 * a);
    EXPECT_NEAR(r.fwhm / tt.fwhm, 2.0, 0.2);
}

TEST(HairBsdf, SigmaAFromConcentrationIsLinear) {
    const glm::vec3 eu = sigma_a_from_concentration(1.f, 0.f);
    EXPECT_FLOAT_EQ(eu.x, 0.419f);
    EXPECT_FLOAT_EQ(eu.y, 0.697f);
    EXPECT_FLOAT_EQ(eu.z, 1.37f);
    const glm::vec3 ph = sigma_a_from_concentration(0.f, 1.f);
    EXPECT_FLOAT_EQ(ph.x, 0.187f);
    EXPECT_FLOAT_EQ(ph.y, 0.4f);
    EXPECT_FLOAT_EQ(ph.z, 1.05f);
    const glm::vec3 mix = sigma_a_from_concentration(2.5f, 0.75f);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mix[c], 2.5f * eu[c] + 0.75f * ph[c], 1e-5f);
    EXPECT_EQ(sigma_a_from_concentration(0.f, 0.f), glm::vec3(0.f));
}

TEST(HairBsdf, SigmaAFromMelaninFollowsCyclesMapping) {
    EXPECT_EQ(sigma_a_from_melanin(0.f, 0.4f), glm::vec3(0.f));
    // Cycles: concentration = -ln(1 - melanin), split by redness.
    const float m = 0.55f, r = 0.15f, conc = -std::log(1.f - m);
    const glm::vec3 expect = sigma_a_from_concentration(conc * (1.f - r), conc * r);
    const glm::vec3 got = sigma_a_from_melanin(m, r);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expect[c], 1e-5f);
    // Darker with more melanin.
    EXPECT_GT(sigma_a_from_melanin(0.8f, 0.f).x, sigma_a_from_melanin(0.5f, 0.f).x);
    const glm::vec3 red = sigma_a_from_melanin(0.5f, 1.f), brown = sigma_a_from_melanin(0.5f, 0.f);
    // Pheomelanin absorbs red relatively less (against blue) than eumelanin: redder hair.
    EXPECT_LT(red.x / red.z, brown.x / brown.z);
    EXPECT_TRUE(finite(sigma_a_from_melanin(1.f, 0.5f)));
}

TEST(HairBsdf, SigmaAFromReflectance) {
    // Chiang eq. 9 at beta_n = 0.3: denominator 5.888..., colour 0.5.
    const double d = 5.969 - 0.215 * 0.3 + 2.532 * 0.09 - 10.73 * 0.027 + 5.574 * 0.0081 + 0.245 * 0.00243;
    const double expect = std::pow(std::log(0.5) / d, 2.0);
    const glm::vec3 s = sigma_a_from_reflectance(glm::vec3(0.5f, 1.f, 0.2f), 0.3f);
    EXPECT_NEAR(s.x, expect, 1e-6);
    EXPECT_FLOAT_EQ(s.y, 0.f);  // white hair absorbs nothing
    EXPECT_GT(s.z, s.x);        // darker channel absorbs more
    EXPECT_TRUE(finite(sigma_a_from_reflectance(glm::vec3(0.f), 1.f)));
}

}  // namespace
}  // namespace strandlab
