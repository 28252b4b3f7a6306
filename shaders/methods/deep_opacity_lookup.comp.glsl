#version 460
// deep-opacity, dom_lookup: per vertex and light, the crossings in front of the vertex from
// its map: its depth behind each of the 4 nearest texels' start depth picks a layer, the
// cumulative crossings are interpolated linearly between the layer's bounds and then
// bilinearly between the texels; transmittance = t^crossings, times the share of the 4
// texels whose mesh depth is not in front of the vertex (the head blocks). Lights without
// a map get 1. Written as 4 x unorm8 per uint (shade.comp.glsl reads it).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "methods/deep_opacity_common.glsl"
#define VERTEX_LIST_BINDING 7
#include "shared/vertex_list.glsl"
layout(local_size_x = VERTEX_LIST_GROUP) in;  // over the vertex list

layout(std430, binding = 0) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 1) readonly buffer DomLights { DomLight dom_lights[]; };
layout(std430, binding = 2) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 3) readonly buffer DomDepth { uint dom_depth[]; };
layout(std430, binding = 4) readonly buffer DomMeshDepth { uint dom_mesh_depth[]; };
layout(std430, binding = 5) readonly buffer DomLayers { uint dom_layers[]; };
layout(std430, binding = 6) writeonly buffer LightVisibility { uint light_visibility[]; };

// Cumulative crossings in front of depth `depth` in one texel.
float texel_crossings(uint texel, float depth, float spacing) {
    uint key = dom_depth[texel];
    if (key == DOM_EMPTY_DEPTH) return 0.0;  // no hair in this texel
    float start = dom_depth_value(key);
    uint layers = pc.dims.y;
    float x = max(depth - start, 0.0) / spacing;
    float k = floor(x);
    if (k >= float(layers)) return uintBitsToFloat(dom_layers[texel * layers + layers - 1u]);
    uint ki = uint(k);
    float before = ki == 0u ? 0.0 : uintBitsToFloat(dom_layers[texel * layers + ki - 1u]);
    float after = uintBitsToFloat(dom_layers[texel * layers + ki]);
    return mix(before, after, x - k);
}

float light_transmittance(uint map, vec3 p, float t_fibre) {
    DomLight L = dom_lights[map];
    DomProj q = dom_project(L, p);
    if (!q.valid) return 1.0;
    uint n = pc.dims.x, base = map * n * n;
    vec2 f = q.tex - 0.5;
    ivec2 i0 = ivec2(floor(f));
    vec2 w = f - vec2(i0);
    float bias = pc.knobs.y * max(dom_texel_size(L, q.depth).x, dom_texel_size(L, q.depth).y);
    float crossings = 0.0, lit = 0.0;
    for (int k = 0; k < 4; ++k) {
        ivec2 t = i0 + ivec2(k & 1, k >> 1);
        float wk = ((k & 1) != 0 ? w.x : 1.0 - w.x) * ((k >> 1) != 0 ? w.y : 1.0 - w.y);
        t = clamp(t, ivec2(0), ivec2(int(n) - 1));  // clamp to the edge: the map covers the groom
        uint texel = base + uint(t.y) * n + uint(t.x);
        crossings += wk * texel_crossings(texel, q.depth, L.scale.w);
        uint mesh = dom_mesh_depth[texel];
        lit += wk * (mesh == DOM_EMPTY_DEPTH || q.depth <= dom_depth_value(mesh) + bias ? 1.0 : 0.0);
    }
    return clamp(lit * crossings_to_transmittance(crossings, t_fibre), 0.0, 1.0);
}

void main() {
    ModelGpu m = models[pc.extra.x];
    uint i;
    if (!listed_vertex(pc.extra.x, m.render.x, i)) return;
    uint v = m.vertices.x + i;
    vec3 p = positions[v].xyz;
    uint stride = m.vertices.z, lights = pc.extra.y;
    for (uint s = 0u; s < stride; ++s) {
        vec4 packed = vec4(1.0);
        for (uint c = 0u; c < 4u; ++c) {
            uint l = 4u * s + c;
            if (l >= lights) break;
            uint map = map_of_light(l);
            if (map != DOM_NO_MAP) packed[c] = light_transmittance(map, p, m.shadow.x);
        }
        light_visibility[v * stride + s] = packUnorm4x8(packed);
    }
}
