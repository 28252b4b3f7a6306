#version 460
// cull_finalize: per model, the rasterizer's indirect dispatch from the visible count. (The
// visible segments' bounds, cull[m].bounds, size the model's atlas space: atlas_alloc reads
// them there.)
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) buffer CullState { CULL_STATE_MEMBERS; };

void main() {
    uint m = gl_GlobalInvocationID.x;
    if (m >= frame.screen.w) return;
    cull[m].args.x = (cull[m].args.w + 63u) / 64u;
}
