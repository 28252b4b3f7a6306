#version 460
// shade: per-vertex Marschner shading of every light (strand-space shading, the talk).
// It runs on the vertex list (shared/vertex_list.glsl). Light visibility comes from the selected back end as 8-bit transmittance per vertex and
// light (USE_VISIBILITY = 1) or is 1 (unshadowed). Lights that cast no shadows follow the
// talk's rule: their transmission lobes (TT, TRT) are switched off. A model with dual
// scattering (ModelGpu::shadow.y) adds multiple scattering to the shadow-casting lights
// from the crossings its transmittance stands for (shared/dual_scattering.h).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "shared/lights.glsl"
#include "shared/dual_scattering.h"
#define VERTEX_LIST_BINDING 7
#include "shared/vertex_list.glsl"
layout(local_size_x = VERTEX_LIST_GROUP) in;
layout(constant_id = 0) const uint USE_VISIBILITY = 0;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 3) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 4) readonly buffer LightVisibility { uint light_visibility[]; };  // 4 x unorm8 per uint
layout(std430, binding = 5) writeonly buffer Shaded { uint shaded[]; };  // words: see shared/drawn_vertex.h
layout(std430, binding = 6) readonly buffer DualScattering { DualScatteringBin ds_table[]; };  // DS_BINS per groom
layout(push_constant) uniform Push { ModelPush pc; };

void main() {
    ModelGpu m = models[pc.model];
    // The listed vertices only: those of visible segments (the LOD stride and culling).
    uint i;
    if (!listed_vertex(pc.model, m.render.x, i)) return;
    uint v = m.vertices.x + i;
    uint f = vertex_flags[v];
    vec3 p = positions[v].xyz;
    vec3 next = (f & VERTEX_HAS_NEXT) != 0u ? positions[v + 1].xyz : p;
    vec3 prev = (f & VERTEX_HAS_PREV) != 0u ? positions[v - 1].xyz : p;
    vec3 d = next - prev;
    vec3 t = dot(d, d) > 1e-24 ? normalize(d) : vec3(0.0, 1.0, 0.0);  // repeated vertices: any tangent
    vec3 wo = normalize(frame.eye_focal.xyz - p);
    HairShadingParams hp = hair_params(m.material0, m.material1, m.lobe_scale);
    vec3 radiance = vec3(0.0);
    for (uint l = 0; l < frame.lights.x; ++l) {
        LightSample ls = sample_light(frame.light[l], p);
        if (all(equal(ls.irradiance, vec3(0.0)))) continue;
        HairShadingParams lp = hp;
        if (!ls.shadows) lp.lobe_scale.yz = vec2(0.0);
        float vis = 1.0;
        if (USE_VISIBILITY == 1u && ls.shadows) vis = unpackUnorm4x8(light_visibility[v * m.vertices.z + l / 4u])[l % 4u];
        float cos_i = sqrt(max(1.0 - sq(dot(ls.wi, t)), 0.0));
        HairLobes lobes = hair_lobes(lp, t, wo, ls.wi);
        vec3 s;
        if (m.shadow.y > 0.5 && ls.shadows) {
            float x = ds_bin_position(dot(ls.wi, t));
            uint k = min(uint(x), DS_BINS - 2u), row = m.vertices.w * DS_BINS + k;
            DualScatteringBin b = ds_lerp(ds_table[row], ds_table[row + 1u], x - float(k));
            DualScatteringParams dp = DualScatteringParams(m.shadow.z, m.shadow.w);
            s = ds_shading(lp, lobes, b, dp, vis, ds_crossings(vis, m.shadow.x));
        } else {
            s = hair_lobes_sum(lp, lobes) * vis;
        }
        radiance += s * ls.irradiance * cos_i;
    }
    uint slot = m.render.x + i;
    if (frame.lights.z == SHADED_RGB9E5) {
        shaded[slot] = pack_rgb9e5(radiance);
    } else {
        shaded[3u * slot] = floatBitsToUint(radiance.x);
        shaded[3u * slot + 1u] = floatBitsToUint(radiance.y);
        shaded[3u * slot + 2u] = floatBitsToUint(radiance.z);
    }
}
