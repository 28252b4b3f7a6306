// deep-opacity: the buffer struct and constants that C++ (methods/deep_opacity.cpp) and the
// shaders (shaders/methods/deep_opacity_*.glsl) share, defined once.
#ifndef STRANDLAB_DEEP_OPACITY_TYPES_H
#define STRANDLAB_DEEP_OPACITY_TYPES_H
#include "shared/prelude.h"

SL_NAMESPACE_BEGIN

SL_CONST uint DOM_EMPTY_DEPTH = 0xFFFFFFFFu;  // no hair (or no mesh) in the texel: above every key

// The light frame of one map (buffer `dom_lights`), rewritten every frame by deep_opacity_setup.
struct DomLight {
    vec4 origin_kind;   // xyz: origin (ortho: bounds centre; perspective: light position); w: 1 = perspective
    vec4 axis_u;        // xyz: right; w: lowest u (ortho: world units; perspective: tangent)
    vec4 axis_v;        // xyz: up; w: lowest v
    vec4 axis_w;        // xyz: direction the light travels (the map's depth axis); w: depth offset
    vec4 scale;         // x, y: texels per unit of u, v; z: depth extent of the groom; w: layer spacing (world)
    vec4 pad;
};

SL_NAMESPACE_END
#endif
