#version 460
// sort_scatter: each visible segment to its bucket's next slot (counting sort; order inside
// a bucket is arbitrary, the rasterizer's Morton sort refines it per workgroup).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer CullState { CULL_STATE_MEMBERS; };
layout(std430, binding = 3) readonly buffer CullList { uint cull_list[]; };
layout(std430, binding = 4) readonly buffer SegmentBucket { uint segment_bucket[]; };
layout(std430, binding = 5) buffer SortCursor { uint sort_cursor[]; };
layout(std430, binding = 6) writeonly buffer RasterList { uint raster_list[]; };
layout(push_constant) uniform Push { ModelPush pc; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= cull[pc.model].args.w) return;
    uint base = models[pc.model].render.x;
    uint dst = atomicAdd(sort_cursor[pc.model * frame.cull.z + segment_bucket[base + i]], 1u);
    raster_list[base + dst] = cull_list[base + i];
}
