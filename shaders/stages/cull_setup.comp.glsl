#version 460
// cull_setup: resets the cull pass's per-model counters and bounds, and bounds the atlas
// downscale from the transform's (all-vertex) screen bounds: the visible segments' bounds
// are inside them, so atlas_alloc will not downscale more. The cull tests pad by it.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/atlas_alloc.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer ModelScreen { ivec4 model_screen[]; };
layout(std430, binding = 2) buffer CullState { CULL_STATE_MEMBERS; };

void main() {
    uint i = gl_LocalInvocationID.x, count = frame.screen.w;
    for (uint m = i; m < count; m += 64u) {
        cull[m].args = uvec4(0u, 1u, 1u, 0u);
        cull[m].bounds = ivec4(0x7fffffff, 0x7fffffff, -0x7fffffff, -0x7fffffff);
    }
    if (i != 0u) return;
    uint shift = 0u;
    for (; shift < MAX_ATLAS_SHIFT; ++shift) {
        uint need = 0u;
        for (uint m = 0u; m < count; ++m) {
            uvec4 r = atlas_rect_for(model_screen[m], frame.screen.xy, shift);
            need += r.z * r.w;
        }
        if (need <= frame.screen.z) break;
    }
    cull_globals = uvec4(shift, 0u, 0u, 0u);
}
