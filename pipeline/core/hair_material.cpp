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
