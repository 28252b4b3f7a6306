#version 460
// volume_raymarch from the `density_atlas` 3D image, the environment's directions read beyond
// their first voxels from the far field `environment_far` (methods/volume_raymarch.glsl,
// methods/environment_far.glsl).
#extension GL_GOOGLE_include_directive : require
#define DENSITY_ATLAS 1
#define ENVIRONMENT_FAR 1
#include "methods/volume_raymarch.glsl"
