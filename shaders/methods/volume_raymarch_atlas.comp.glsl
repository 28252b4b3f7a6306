#version 460
// volume_raymarch, the density sampled from the `density_atlas` 3D image with the texture
// unit's trilinear filtering (methods/volume_raymarch.glsl).
#extension GL_GOOGLE_include_directive : require
#define DENSITY_ATLAS 1
#include "methods/volume_raymarch.glsl"
