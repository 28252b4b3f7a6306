#version 460
// cull_finalize: per model, the rasterizer's indirect dispatch from the visible count and
// the model's screen bounds from its visible segments (they size its atlas space).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) buffer CullState { uvec4 cull_globals; CullModelGpu cull[]; };

void main() {
    uint m = gl_GlobalInvocationID.x;
    if (m >= frame.screen.w) return;
    cull[m].args.x = (cull[m].args.w + 63u) / 64u;
    models[m].screen_bounds = cull[m].bounds;
}
