#version 460
// deep-opacity, dom_accumulate: every segment sample adds its expected fibre crossings
// (fixed point) to the layer of its depth behind the texel's start depth; layer k covers
// [k, k+1) layer spacings, the last one everything beyond. One lane per segment, maps in y.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "methods/deep_opacity_common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer DomLights { DomLight dom_lights[]; };
layout(std430, binding = 1) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 2) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 3) readonly buffer DomDepth { uint dom_depth[]; };
layout(std430, binding = 4) buffer DomLayers { uint dom_layers[]; };

void main() {
    uint v = DOM_ITEM, map = gl_WorkGroupID.y;
    if (v >= pc.dims.w || (vertex_flags[v] & VERTEX_HAS_NEXT) == 0u) return;
    DomLight L = dom_lights[map];
    vec4 q0 = positions[v], q1 = positions[v + 1];
    DomProj a = dom_project(L, q0.xyz), b = dom_project(L, q1.xyz);
    if (!a.valid && !b.valid) return;
    uint n = pc.dims.x, layers = pc.dims.y, samples = dom_sample_count(a, b);
    float crossings = dom_segment_crossings(L, q0.xyz, q1.xyz, 0.5 * (q0.w + q1.w), 0.5 * (a.depth + b.depth));
    // Fixed point per sample; a degenerate (huge) radius cannot overflow a texel on its own.
    uint add = uint(min(crossings / float(samples), 1024.0) * DOM_CROSSING_SCALE + 0.5);
    if (add == 0u) return;
    uint base = map * n * n;
    for (uint i = 0u; i < samples; ++i) {
        DomProj s = dom_project(L, mix(q0.xyz, q1.xyz, (float(i) + 0.5) / float(samples)));
        int t = dom_texel(s.tex, n);
        if (!s.valid || t < 0) continue;
        float start = dom_depth_value(dom_depth[base + uint(t)]);
        float k = floor(max(s.depth - start, 0.0) / L.scale.w);
        uint layer = uint(min(k, float(layers - 1u)));
        atomicAdd(dom_layers[(base + uint(t)) * layers + layer], add);
    }
}
