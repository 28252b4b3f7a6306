#version 460
// simulate, the head SDF sampled from the 3D image `head_sdf_image` with the texture unit's
// trilinear filter (stages/simulate.glsl).
#extension GL_GOOGLE_include_directive : require
#define SDF_IMAGE 1
#include "stages/simulate.glsl"
