#version 460
// deep-opacity, dom_depth: the nearest hair depth per texel of every map (the start of its
// opacity layers), from the same segment samples the accumulation takes; atomicMin on
// order-preserving keys of the depths. One lane per segment, maps in y.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "methods/deep_opacity_common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer DomLights { DomLight dom_lights[]; };
layout(std430, binding = 1) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 2) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 3) buffer DomDepth { uint dom_depth[]; };

void main() {
    uint v = DOM_ITEM, map = gl_WorkGroupID.y;
    if (v >= pc.dims.w || (vertex_flags[v] & VERTEX_HAS_NEXT) == 0u) return;
    DomLight L = dom_lights[map];
    vec3 p0 = positions[v].xyz, p1 = positions[v + 1].xyz;
    DomProj a = dom_project(L, p0), b = dom_project(L, p1);
    if (!a.valid && !b.valid) return;
    uint n = pc.dims.x, samples = dom_sample_count(a, b);
    uint base = map * n * n;
    for (uint i = 0u; i < samples; ++i) {
        DomProj s = dom_project(L, mix(p0, p1, (float(i) + 0.5) / float(samples)));
        int t = dom_texel(s.tex, n);
        if (!s.valid || t < 0) continue;
        atomicMin(dom_depth[base + uint(t)], dom_depth_key(s.depth));
    }
}
