#version 460
// density_atlas into the two-channel 32-bit float image: density and its square
// (a cone_model with the variance; methods/density_atlas.glsl).
#extension GL_GOOGLE_include_directive : require
#define DENSITY_ATLAS_FORMAT rg32f
#define DENSITY_ATLAS_MAX 3.4028235e38
#define DENSITY_ATLAS_MOMENTS 1
#include "methods/density_atlas.glsl"
