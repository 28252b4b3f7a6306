// The hair BSDF of Chiang, Bitterli, Tappan and Burley 2016, "A Practical and Controllable
// Hair and Fur Model for Production Path Tracing": R, TT, TRT and a residual lobe, with
// longitudinal roughness beta_m, azimuthal roughness beta_n, cuticle tilt alpha, index eta
// and absorption sigma_a (per unit fibre radius), with importance sampling.
//
// Local frame: +x along the fibre (tangent), +y across it in the plane of the ray (the
// offset h measures position along y), +z = x cross y. All directions point away from
// the surface. wo: towards the viewer, wi: towards the light.
#pragma once
#include "pipeline/core/math.h"

namespace strandlab {

struct HairBsdfParams {
    float beta_m = 0.3f;      // [0,1]
    float beta_n = 0.3f;      // [0,1]
    float alpha_deg = 2.f;
    float eta = 1.55f;
    glm::vec3 sigma_a{0.f};   // absorption coefficient per unit radius
};

class HairBsdf {
public:
    HairBsdf(const HairBsdfParams& p, float h);  // h in [-1,1], offset across the fibre

    // The integrand factor S(wo,wi)·|cos theta_i|: the radiance reflected towards wo is
    // the integral of eval(wo,wi) L(wi) dwi. A lossless fibre integrates to 1.
    glm::vec3 eval(const glm::vec3& wo, const glm::vec3& wi) const;

    struct Sample {
        glm::vec3 wi;
        glm::vec3 weight;  // eval(wo,wi) / pdf
        float pdf;         // solid-angle density
    };
    // u: four uniform numbers in [0,1).
    Sample sample(const glm::vec3& wo, const glm::vec4& u) const;
    float pdf(const glm::vec3& wo, const glm::vec3& wi) const;

private:
    HairBsdfParams p_;
    float h_, gamma_o_;
    float v_[4];                 // longitudinal variances per lobe (p = 0..2, residual)
    float s_;                    // azimuthal logistic scale
    float sin2k_alpha_[3], cos2k_alpha_[3];
};

// Absorption from melanin concentrations (Chiang 2016, eq. 6): eumelanin and pheomelanin.
glm::vec3 sigma_a_from_concentration(float eumelanin, float pheomelanin);
// The scene's material (melanin + redness share) mapped to concentrations, then sigma_a.
glm::vec3 sigma_a_from_melanin(float melanin, float redness);
// Absorption that gives a desired multiple-scattering colour (Chiang 2016, eq. 9).
glm::vec3 sigma_a_from_reflectance(const glm::vec3& color, float beta_n);

}  // namespace strandlab
