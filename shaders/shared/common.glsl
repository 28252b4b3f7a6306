// GLSL-only helpers shared by the shaders.
#ifndef STRANDLAB_COMMON_GLSL
#define STRANDLAB_COMMON_GLSL
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_scalar_block_layout : require
#include "shared/gpu_types.h"

const float PI = 3.14159265358979;

float sq(float x) { return x * x; }

// The members of buffer `cull_state`'s block (header of CULL_HEADER_UINTS, shared/gpu_types.h):
// layout(std430, binding = N) buffer CullState { CULL_STATE_MEMBERS; };
#define CULL_STATE_MEMBERS uvec4 cull_globals; CullModelGpu cull[]

// Linear view depth (distance along the view direction) of a world position.
float view_depth(mat4 view, vec3 p) { return -(view * vec4(p, 1.0)).z; }

#endif

#ifndef STRANDLAB_TRANSMITTANCE
#define STRANDLAB_TRANSMITTANCE
// n fibre crossings keep t^n of the light (pipeline/core/hair_material.h).
float crossings_to_transmittance(float n, float t_fibre) { return pow(t_fibre, max(n, 0.0)); }
#endif
