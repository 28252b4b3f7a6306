#version 460
// vertex_list: the compacted list of the vertices that shading reads (issue 9 item 2: shade
// only what is visible). A vertex is listed when it starts or ends a segment the rasterizer
// may draw: with MODE = VERTEX_LIST_VISIBLE a segment whose bit the cull pass raised, with
// VERTEX_LIST_DRAWN any drawn segment (the LOD stride skips odd vertices), of a model that has
// atlas space (atlas.z); VERTEX_LIST_ALL lists every vertex of the drawn prefix. One atomicAdd
// per subgroup reserves its slots; the list's order varies, its set does not.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/raster_math.h"
#include "shared/vertex_list.glsl"
layout(local_size_x = 128) in;  // a model of 2^22 vertices in 32768 groups
layout(constant_id = 0) const uint MODE = VERTEX_LIST_DRAWN;

layout(std430, binding = 0) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 1) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 2) readonly buffer SegmentVisible { uint segment_visible[]; };  // VISIBLE only
layout(std430, binding = 3) writeonly buffer VertexList { uint vertex_list[]; };
layout(std430, binding = 4) buffer VertexListArgs { uvec4 vertex_list_args[]; };
layout(std430, binding = 5) readonly buffer ModelAtlas { ModelAtlasGpu model_atlas[]; };
layout(push_constant) uniform Push { ModelPush pc; };

// Whether model-local vertex s starts a listed segment, and the vertex that segment ends at.
bool starts_segment(ModelGpu m, uint s, uint stride, out uint end) {
    uint f0 = vertex_flags[m.vertices.x + s];
    uint f1 = (stride > 1u && (f0 & VERTEX_HAS_NEXT) != 0u) ? vertex_flags[m.vertices.x + s + 1u] : 0u;
    uint span = segment_span(stride, f0, f1);
    end = s + span;
    if (span == 0u) return false;
    if (MODE != VERTEX_LIST_VISIBLE) return true;
    return ((segment_visible[segment_visible_word(m.vertices, s)] >> (s % 32u)) & 1u) != 0u;
}

void main() {
    ModelGpu m = models[pc.model];
    uint i = gl_GlobalInvocationID.x;
    // Zero-group dispatches stay zero: y and z are set by one lane of every dispatch.
    if (i == 0u) {
        vertex_list_args[pc.model].y = 1u;
        vertex_list_args[pc.model].z = 1u;
    }
    bool listed = false;
    // No early return: every lane takes part in the subgroup operations below.
    if (i < m.vertices.y) {
        if (MODE == VERTEX_LIST_ALL) {
            listed = true;
        } else if (model_atlas[pc.model].atlas.z != 0u) {
            uint stride = max(m.draw.x, 1u), end;
            uint f = vertex_flags[m.vertices.x + i];
            listed = starts_segment(m, i, stride, end);
            // The segment ending here starts one or (LOD stride 2) two vertices back.
            if (!listed && (f & VERTEX_HAS_PREV) != 0u) {
                listed = starts_segment(m, i - 1u, stride, end) && end == i;
                if (!listed && stride > 1u && (vertex_flags[m.vertices.x + i - 1u] & VERTEX_HAS_PREV) != 0u)
                    listed = starts_segment(m, i - 2u, stride, end) && end == i;
            }
        }
    }
    uvec4 ballot = subgroupBallot(listed);
    uint n = subgroupBallotBitCount(ballot);
    if (n == 0u) return;  // uniform
    uint base = 0u;
    if (subgroupElect()) {
        base = atomicAdd(vertex_list_args[pc.model].w, n);
        // The largest end over the subgroups is the list's length: its groups, without a
        // second pass.
        atomicMax(vertex_list_args[pc.model].x, (base + n + VERTEX_LIST_GROUP - 1u) / VERTEX_LIST_GROUP);
    }
    base = subgroupBroadcastFirst(base);
    if (listed) vertex_list[m.render.x + base + subgroupBallotExclusiveBitCount(ballot)] = i;
}
