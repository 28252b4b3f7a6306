// The vertex list as its consumers read it (shade and the methods' per-vertex passes). Define
// VERTEX_LIST_BINDING before including: the list and its per-model arguments take that
// binding and the next. The arguments (buffer `vertex_list_args`, one uvec4 per model) are
// xyz: the indirect dispatch in VERTEX_LIST_GROUP lanes, w: the listed count; the list holds
// model-local vertex indices from the model's first vertex on (pipeline/stages/vertex_list.h).
#ifndef STRANDLAB_VERTEX_LIST_GLSL
#define STRANDLAB_VERTEX_LIST_GLSL

// The 32-bit word of segment `seg`'s visibility bit in `segment_visible`: each model's bits
// start on a word boundary (cull.comp.glsl writes them, vertex_list.comp.glsl reads them).
uint segment_visible_word(uvec4 vertices, uint seg) { return vertices.x / 32u + vertices.w + seg / 32u; }

#ifdef VERTEX_LIST_BINDING
layout(std430, binding = VERTEX_LIST_BINDING) readonly buffer VertexList { uint vertex_list[]; };
layout(std430, binding = VERTEX_LIST_BINDING + 1) readonly buffer VertexListArgs { uvec4 vertex_list_args[]; };

// This invocation's listed vertex of `model` (model-local index), false past the list's end;
// `first_slot` is the model's ModelGpu.render.x (the list is a drawn-vertex buffer).
bool listed_vertex(uint model, uint first_slot, out uint i) {
    uint k = gl_GlobalInvocationID.x;
    i = 0u;
    if (k >= vertex_list_args[model].w) return false;
    i = vertex_list[first_slot + k];
    return true;
}
#endif
#endif
