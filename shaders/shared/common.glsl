// GLSL-only helpers shared by the shaders.
#ifndef STRANDLAB_COMMON_GLSL
#define STRANDLAB_COMMON_GLSL
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_scalar_block_layout : require
#include "shared/gpu_types.h"

const float PI = 3.14159265358979;

float sq(float x) { return x * x; }

// Linear view depth (distance along the view direction) of a world position.
float view_depth(mat4 view, vec3 p) { return -(view * vec4(p, 1.0)).z; }

#endif
