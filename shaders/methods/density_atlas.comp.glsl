#version 460
// density_atlas into the 32-bit float image (methods/density_atlas.glsl).
#extension GL_GOOGLE_include_directive : require
#define DENSITY_ATLAS_FORMAT r32f
#define DENSITY_ATLAS_MAX 3.4028235e38
#include "methods/density_atlas.glsl"
