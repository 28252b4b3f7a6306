#version 460
// probes_trace, the density read from the `density` buffer, trilinear in the shader
// (methods/probes_trace.glsl).
#extension GL_GOOGLE_include_directive : require
#include "methods/probes_trace.glsl"
