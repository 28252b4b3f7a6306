// Hair absorption from the scene's material, shared by the real-time shading and the
// references so both see the same fibre.
#pragma once
#include "pipeline/core/scene.h"

namespace strandlab {

// sigma_a per unit fibre radius from eumelanin and pheomelanin concentrations
// (Chiang et al. 2016, eq. 6).
glm::vec3 absorption_from_concentrations(float eumelanin, float pheomelanin);

// The material's absorption: `sigma_a` if given, else from `melanin` in [0,1] and
// `melanin_redness` (the pheomelanin share), mapped to a concentration as Blender's
// Principled Hair BSDF does (concentration = -ln(1 - melanin)), so a strandlab scene and
// its Blender export describe the same fibre.
glm::vec3 hair_absorption(const HairMaterial& m);

}  // namespace strandlab
