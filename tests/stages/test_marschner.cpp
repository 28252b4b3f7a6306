// The real-time Marschner model (shaders/shared/marschner.h) integrated numerically on the
// CPU: it must not create energy, stay finite in degenerate configurations, and respond
// to its parameters in the physical direction.
#include <gtest/gtest.h>

#include <random>

#include "shared/marschner.h"

using namespace strandlab::shader;

namespace {

glm::vec3 uniform_sphere(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.f, 1.f);
    float z = 1.f - 2.f * u(rng), r = std::sqrt(std::max(0.f, 1.f - z * z)), a = 2.f * PI * u(rng);
    return {r * std::cos(a), r * std::sin(a), z};
}

// Integral of S(wo, wi) cos(theta_i) over the sphere of wi: the fraction of light a fibre
// scatters towards wo out of a uniform white environment.
glm::vec3 albedo(const HairShadingParams& p, const glm::vec3& wo, int n, uint32_t seed) {
    std::mt19937 rng(seed);
    const glm::vec3 t(0.f, 1.f, 0.f);
    glm::dvec3 sum(0.0);
    for (int i = 0; i < n; ++i) {
        glm::vec3 wi = uniform_sphere(rng);
        float cos_i = std::sqrt(std::max(0.f, 1.f - sq(glm::dot(wi, t))));
        sum += glm::dvec3(hair_shading(p, t, wo, wi) * cos_i);
    }
    return glm::vec3(sum * (4.0 * M_PI / n));
}

HairShadingParams params(float beta_m, float beta_n, glm::vec3 sigma_a) {
    return hair_params(glm::vec4(4e-5f, beta_m, beta_n, glm::radians(2.f)), glm::vec4(sigma_a, 1.55f),
                       glm::vec4(1.f, 1.f, 1.f, 0.f));
}

}  // namespace

// Karis's R approximation and the single-h attenuations are not exactly energy
// conserving; measured (this test, 200k samples): at most 1.17 at beta_m = 0.1, below 1 from
// beta_m = 0.3 on. The bound guards against normalization bugs (which gave 2x to 10x).
TEST(Marschner, LosslessFibreDoesNotCreateEnergy) {
    std::mt19937 rng(3);
    float worst = 0.f;
    for (float bm : {0.1f, 0.3f, 0.5f, 0.7f, 0.9f})
        for (float bn : {0.1f, 0.3f, 0.5f, 0.7f, 0.9f}) {
            glm::vec3 wo = uniform_sphere(rng);
            glm::vec3 a = albedo(params(bm, bn, glm::vec3(0.f)), wo, 200000, 7);
            // Single scattering only (no residual lobe): between half and all of the energy.
            worst = std::max(worst, a.x);
            EXPECT_LT(a.x, bm < 0.2f ? 1.2f : 1.05f) << "beta_m " << bm << " beta_n " << bn;
            EXPECT_GT(a.x, 0.3f) << "beta_m " << bm << " beta_n " << bn;
        }
    std::printf("largest albedo of a lossless fibre: %.3f\n", worst);
}

TEST(Marschner, AbsorptionDarkensAndTints) {
    glm::vec3 wo = glm::normalize(glm::vec3(0.3f, 0.2f, 1.f));
    glm::vec3 clear = albedo(params(0.3f, 0.3f, glm::vec3(0.f)), wo, 100000, 1);
    glm::vec3 brown = albedo(params(0.3f, 0.3f, glm::vec3(0.4f, 0.7f, 1.4f)), wo, 100000, 1);
    EXPECT_LT(brown.x, clear.x);
    EXPECT_GT(brown.x, brown.y);
    EXPECT_GT(brown.y, brown.z);
}

TEST(Marschner, DegenerateConfigurationsAreFinite) {
    const glm::vec3 t(0.f, 1.f, 0.f);
    for (float b : {0.01f, 0.3f, 1.f}) {
        HairShadingParams p = params(b, b, glm::vec3(0.5f));
        for (glm::vec3 wo : {t, -t, glm::vec3(1, 0, 0), glm::normalize(glm::vec3(1e-7f, 1, 0))})
            for (glm::vec3 wi : {t, -t, glm::vec3(-1, 0, 0), glm::vec3(0, 0, 1), wo}) {
                glm::vec3 s = hair_shading(p, t, wo, wi);
                for (int c = 0; c < 3; ++c) {
                    EXPECT_TRUE(std::isfinite(s[c])) << b;
                    EXPECT_GE(s[c], 0.f);
                }
            }
    }
}
