#version 460
// simulate, the head SDF read from the buffer `head_sdf` (stages/simulate.glsl).
#extension GL_GOOGLE_include_directive : require
#include "stages/simulate.glsl"
