#version 460
// probes_lookup: per vertex, the basis coefficients interpolated linearly between the two
// nearest probes along its strand (the basis is linear, so this interpolates the visibility
// functions), evaluated in the direction of each shadow-casting light, clamped to [0, 1]:
// one lookup serves every light. Output: light_visibility, 4 x unorm8 per uint.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "shared/lights.glsl"
#include "methods/probes_basis.h"
#define VERTEX_LIST_BINDING 7
#include "shared/vertex_list.glsl"
layout(local_size_x = VERTEX_LIST_GROUP) in;  // over the vertex list
layout(constant_id = 0) const uint BASIS = 0;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 3) readonly buffer ProbeVertex { uint probe_vertex[]; };
layout(std430, binding = 4) readonly buffer VertexProbe { uint vertex_probe[]; };
layout(std430, binding = 5) readonly buffer ProbeCoeffs { float probe_coeffs[]; };
layout(std430, binding = 6) writeonly buffer LightVisibility { uint light_visibility[]; };
layout(push_constant) uniform Push { ProbesLookupPush pc; };
#include "methods/probes_pair.glsl"

void main() {
    ModelGpu m = models[pc.model];
    uint i;
    if (!listed_vertex(pc.model, m.render.x, i)) return;
    uint v = m.vertices.x + i;
    uint k, k1;
    float w = probes_pair(v, pc.probe_total, k, k1);
    uint n = probes_coeff_count(BASIS);
    float c[9] = float[9](0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (uint r = 0u; r < n; ++r) c[r] = mix(probe_coeffs[k * n + r], probe_coeffs[k1 * n + r], w);
    vec3 p = positions[v].xyz;
    uint stride = m.vertices.z;
    for (uint l0 = 0u; l0 < frame.lights.x; l0 += 4u) {
        vec4 vis = vec4(1.0);
        for (uint j = 0u; j < 4u && l0 + j < frame.lights.x; ++j) {
            LightSample ls = sample_light(frame.light[l0 + j], p);
            if (ls.shadows) vis[j] = probes_evaluate(BASIS, pc.sharpness, c, ls.wi);
            if (!(vis[j] >= 0.0)) vis[j] = 1.0;  // NaN packs to an undefined byte: keep it lit
        }
        light_visibility[v * stride + l0 / 4u] = packUnorm4x8(clamp(vis, 0.0, 1.0));
    }
}
