#version 460
// density_atlas into the two-channel 16-bit float image: density and its square
// (density_half with a cone_model with the variance; methods/density_atlas.glsl).
#extension GL_GOOGLE_include_directive : require
#define DENSITY_ATLAS_FORMAT rg16f
#define DENSITY_ATLAS_MAX 65504.0
#define DENSITY_ATLAS_MOMENTS 1
#include "methods/density_atlas.glsl"
