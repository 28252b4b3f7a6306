#version 460
// volume_raymarch, the density read from the `density` buffer with trilinear interpolation
// in the shader (methods/volume_raymarch.glsl).
#extension GL_GOOGLE_include_directive : require
#include "methods/volume_raymarch.glsl"
