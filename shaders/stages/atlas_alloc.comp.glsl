#version 460
// atlas_alloc: each drawn model takes the tiles that cover its real screen bounds from the
// visibility atlas. When they do not all fit, every model's space is downscaled by 2 until
// they do (the talk: the atlas size bounds the rasterization cost). atlas.w keeps the tiles
// the model needs at full resolution: with atlas.z = 0 it tells a model dropped for lack of
// space (w > 0) from one with nothing on screen (w = 0), which the render report needs
// (pipeline/atlas_report.h). The bounds are the transform's (every vertex) or, after
// culling (FROM_CULL), the visible segments' (cull_state).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/atlas_alloc.glsl"
layout(local_size_x = 1) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer ModelScreen { ivec4 model_screen[]; };
layout(std430, binding = 2) readonly buffer CullState { CULL_STATE_MEMBERS; };
layout(std430, binding = 3) writeonly buffer ModelAtlas { ModelAtlasGpu model_atlas[]; };
layout(constant_id = 0) const uint FROM_CULL = 0;  // 1: the visible segments' bounds

const uint MAX_SHIFT = MAX_ATLAS_SHIFT;

uvec4 rect_for(uint i, uint shift) {
    return atlas_rect_for(FROM_CULL == 1u ? cull[i].bounds : model_screen[i], frame.screen.xy, shift);
}

void main() {
    uint count = frame.screen.w, capacity = frame.screen.z;
    uint shift = 0;
    for (; shift <= MAX_SHIFT; ++shift) {
        uint need = 0;
        for (uint i = 0; i < count; ++i) {
            uvec4 r = rect_for(i, shift);
            need += r.z * r.w;
        }
        if (need <= capacity) break;
    }
    shift = min(shift, MAX_SHIFT);
    uint next = 0;
    for (uint i = 0; i < count; ++i) {
        uvec4 r = rect_for(i, shift), full = rect_for(i, 0u);
        bool fits = next + r.z * r.w <= capacity && r.z * r.w > 0u;
        model_atlas[i] = ModelAtlasGpu(fits ? r : uvec4(0), uvec4(next, shift, fits ? 1u : 0u, full.z * full.w));
        if (fits) next += r.z * r.w;
    }
}
