// Lets one header declare structs and constants for both C++ and GLSL (std430 layout:
// only vec4/uvec4/ivec4/mat4 members and scalars in groups of four, so both agree).
#ifndef STRANDLAB_PRELUDE_H
#define STRANDLAB_PRELUDE_H
#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
#define SL_NAMESPACE_BEGIN namespace strandlab::shader { using uint = uint32_t; using glm::vec2; using glm::vec3; using glm::vec4; using glm::uvec4; using glm::ivec4; using glm::ivec2; using glm::uvec2; using glm::mat4;
#define SL_NAMESPACE_END }
#define SL_CONST constexpr
#else
#define SL_NAMESPACE_BEGIN
#define SL_NAMESPACE_END
#define SL_CONST const
#endif
#endif
