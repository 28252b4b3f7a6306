#version 460
// density_atlas into the 16-bit float image (a method's density_half; methods/density_atlas.glsl).
#extension GL_GOOGLE_include_directive : require
#define DENSITY_ATLAS_FORMAT r16f
#define DENSITY_ATLAS_MAX 65504.0
#include "methods/density_atlas.glsl"
