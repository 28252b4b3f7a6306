#version 460
// sort_scatter: each visible segment (its bit in segment_visible) to its bucket's next slot
// of raster_list (counting sort; the order inside a bucket is arbitrary, the rasterizer's
// Morton sort refines it per workgroup). One lane per drawn segment: the bucket is
// recomputed from the clip entries as cull counted it (stages/sort_bucket.glsl), so no
// compacted list or per-segment bucket is kept between the two passes (4 + 4 bytes a drawn
// vertex less render data).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "shared/raster_math.h"
#include "shared/vertex_list.glsl"
#include "stages/sort_bucket.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer ClipVertices { ClipVertex clip[]; };
layout(std430, binding = 3) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 4) readonly buffer SegmentVisible { uint segment_visible[]; };
layout(std430, binding = 5) buffer SortCursor { uint sort_cursor[]; };
layout(std430, binding = 6) writeonly buffer RasterList { uint raster_list[]; };
layout(push_constant) uniform Push { ModelPush pc; };

void main() {
    ModelGpu m = models[pc.model];
    uint seg = gl_GlobalInvocationID.x;
    if (seg >= m.vertices.y) return;
    if (((segment_visible[segment_visible_word(m.vertices, seg)] >> (seg % 32u)) & 1u) == 0u) return;
    uint v = m.vertices.x + seg, stride = max(m.draw.x, 1u), f0 = vertex_flags[v];
    uint span = segment_span(stride, f0, (stride > 1u && (f0 & VERTEX_HAS_NEXT) != 0u) ? vertex_flags[v + 1u] : 0u);
    uint r = m.render.x + seg;  // the drawn-vertex slot; a visible segment has span > 0
    uint bucket = sort_bucket(clip_data(clip[r]), clip_data(clip[r + span]), frame.screen.xy, frame.cull.y);
    uint dst = atomicAdd(sort_cursor[pc.model * frame.cull.z + bucket], 1u);
    raster_list[m.render.x + dst] = seg;
}
