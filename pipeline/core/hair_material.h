// Hair absorption from the scene's material, shared by the real-time shading and the
// references so both see the same fibre.
#pragma once
#include <cmath>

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

namespace strandlab {

// How fibre crossings turn into transmittance, defined once for every method and the
// exact-visibility reference: a shadow ray that crosses n fibres keeps t^n of the light,
// where t = fibre_transmittance(material) is the fraction of light that passes straight
// through one fibre (two refractions and the absorption along the chord, averaged over
// the offset h, luminance-weighted). A mesh blocks the ray completely.
float fibre_transmittance(const HairMaterial& m);
inline float transmittance_from_crossings(float crossings, float t_fibre) { return std::pow(t_fibre, crossings); }

}  // namespace strandlab
