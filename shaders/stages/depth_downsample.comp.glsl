#version 460
// depth_downsample: the meshes' depth downscaled 16x for occlusion culling, keeping the
// farthest depth of each 16x16 block (a segment nearer than that may be visible).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer MeshDepth { float mesh_depth[]; };
layout(std430, binding = 2) writeonly buffer OccDepth { float occ_depth[]; };

void main() {
    uvec2 blocks = (frame.screen.xy + OCCLUSION_BLOCK - 1u) / OCCLUSION_BLOCK;
    uvec2 b = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(b, blocks))) return;
    uvec2 lo = b * OCCLUSION_BLOCK, hi = min(lo + OCCLUSION_BLOCK, frame.screen.xy);
    float d = 0.0;
    for (uint y = lo.y; y < hi.y; ++y)
        for (uint x = lo.x; x < hi.x; ++x) d = max(d, mesh_depth[y * frame.screen.x + x]);
    occ_depth[b.y * blocks.x + b.x] = d;
}
