#include "pipeline/core/hair_material.h"

#include <algorithm>
#include <cmath>

namespace strandlab {

glm::vec3 absorption_from_concentrations(float eumelanin, float pheomelanin) {
    return eumelanin * glm::vec3(0.419f, 0.697f, 1.37f) + pheomelanin * glm::vec3(0.187f, 0.4f, 1.05f);
}

glm::vec3 hair_absorption(const HairMaterial& m) {
    if (m.sigma_a) return *m.sigma_a;
    float qty = -std::log(std::max(1.f - m.melanin, 1e-4f));
    float redness = std::clamp(m.melanin_redness, 0.f, 1.f);
    return absorption_from_concentrations(qty * (1.f - redness), qty * redness);
}

}  // namespace strandlab

namespace strandlab {

static float fresnel(float eta, float cos_i) {
    float sin_t2 = (1.f - cos_i * cos_i) / (eta * eta);
    if (sin_t2 >= 1.f) return 1.f;
    float cos_t = std::sqrt(1.f - sin_t2);
    float rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t), rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    return 0.5f * (rs * rs + rp * rp);
}

float fibre_transmittance(const HairMaterial& m) {
    glm::vec3 sa = hair_absorption(m);
    const int n = 256;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        float h = -1.f + 2.f * (i + 0.5f) / n;
        float cos_g = std::sqrt(std::max(1.f - h * h, 0.f));
        float sin_gt = h / m.eta, cos_gt = std::sqrt(std::max(1.f - sin_gt * sin_gt, 0.f));
        float f = fresnel(m.eta, cos_g);
        glm::vec3 t = (1.f - f) * (1.f - f) * glm::exp(-sa * 2.f * cos_gt);
        sum += 0.2126 * t.x + 0.7152 * t.y + 0.0722 * t.z;
    }
    return float(sum / n);
}

}  // namespace strandlab
