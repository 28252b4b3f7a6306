// Shadow maps (the shadow-maps effect, pipeline/effects/shadow_maps.h), shared by C++ and GLSL:
// one orthographic depth map per shadow-casting directional light, with two layers: layer 0
// holds the meshes, layer 1 the hair's shadow proxies (only their faces turned away from the
// light). Depths are floats in [0, 1] stored as uint bits (atomicMin orders them), cleared
// to SHADOW_EMPTY.
#ifndef STRANDLAB_SHADOW_MAP_H
#define STRANDLAB_SHADOW_MAP_H
#include "shared/gpu_types.h"

SL_NAMESPACE_BEGIN

SL_CONST uint SHADOW_LAYERS = 2;          // meshes, hair proxies
SL_CONST uint SHADOW_EMPTY = 0xFFFFFFFFu;
SL_CONST uint SHADOW_RECEIVES_HAIR = 1u;  // shadow_receiver bit: the proxies' layer shadows this triangle

struct ShadowMapGpu {
    mat4 light_clip;    // world -> (u, v, depth) in [0, 1]^3 (orthographic along the light)
    vec4 direction;     // xyz: the direction the light travels; w: texel edge in world units
    vec4 bias;          // x: receiver normal offset (world units), y: constant depth bias (depth units),
                        // z: depth units per world unit (1 / the map's depth range)
    uvec4 info;         // x: resolution (texels per side), y: PCF radius, z: the light's index
};

struct ShadowFrameGpu {
    uvec4 counts;                      // x: maps, y: mesh triangles, z: proxy triangles, w: resolution
    uvec4 light_map[MAX_LIGHTS / 4];   // per light l: [l / 4][l % 4] = map index + 1, 0 = no map
    ShadowMapGpu map[MAX_LIGHTS];
};

SL_NAMESPACE_END
#endif
