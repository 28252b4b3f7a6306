#version 460
// probes_trace, the density sampled from the `density_atlas` 3D image with the texture unit's
// trilinear filtering (methods/probes_trace.glsl).
#extension GL_GOOGLE_include_directive : require
#define DENSITY_ATLAS 1
#include "methods/probes_trace.glsl"
