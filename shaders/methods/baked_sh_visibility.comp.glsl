#version 460
// baked_sh_visibility: per vertex and light, the baked number of fibre crossings n in the
// light's direction from the vertex's clamped function (methods/baked_sh.h; basis BASIS of
// shaders/methods/baked_basis.h), as t^n in `light_visibility` (4 x unorm8 per uint). One
// dispatch per model. Zonal evaluates in the world direction against the vertex's current
// tangent (from `vertex_flags` and the neighbouring positions, as the shade pass does).
// With LOCAL_FRAME (sh, sg) the coefficients are in the vertex's local frame (strand_frame.h) and the
// light direction is rotated into that frame before the evaluation. That is the same as
// rotating the SH into world space (SH rotation commutes with evaluation:
// sum_k (D(R) c)_k Y_k(w) = sum_k c_k Y_k(R^T w)), and cheaper: one quaternion rotation per
// light, against building and applying the per-band rotation matrices (1 + 9 + 25 terms at
// order 3) per vertex.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "shared/lights.glsl"
#include "methods/strand_frame.h"
#include "methods/baked_basis.h"
#define VERTEX_LIST_BINDING 7
#include "shared/vertex_list.glsl"
layout(local_size_x = VERTEX_LIST_GROUP) in;  // over the vertex list
layout(constant_id = 0) const uint LOCAL_FRAME = 0;  // 1: the bake's frame is not world (BakedSh::frame != 0)
layout(constant_id = 1) const uint BASIS = 0;        // BAKED_BASIS_*

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 3) readonly buffer BakedSh { uint coeffs[]; };  // half floats, two per uint, low half first
layout(std430, binding = 4) writeonly buffer LightVisibility { uint light_visibility[]; };
layout(std430, binding = 5) readonly buffer BakedShFrames { uvec2 frames[]; };  // baked_sh_frames (LOCAL_FRAME only)
layout(std430, binding = 6) readonly buffer VertexFlags { uint vertex_flags[]; };  // zonal only
// size: the order (sh, zonal) or the lobe count (sg); sharpness: sg only.
layout(push_constant) uniform Push { BakedShVisibilityPush pc; };

float coeff(uint i) {
    vec2 h = unpackHalf2x16(coeffs[i >> 1]);
    return (i & 1u) == 0u ? h.x : h.y;
}

void main() {
    ModelGpu m = models[pc.model];
    uint i;
    if (!listed_vertex(pc.model, m.render.x, i)) return;
    uint v = m.vertices.x + i;
    uint count = baked_coeff_count(BASIS, pc.size);
    float c[BAKED_MAX_COEFFS];
    for (uint k = 0u; k < BAKED_MAX_COEFFS; ++k) c[k] = k < count ? coeff(v * count + k) : 0.0;
    vec3 p = positions[v].xyz;
    vec3 t = vec3(0.0, 1.0, 0.0);
    if (BASIS == BAKED_BASIS_ZONAL) {
        uint f = vertex_flags[v];
        vec3 next = (f & VERTEX_HAS_NEXT) != 0u ? positions[v + 1u].xyz : p;
        vec3 prev = (f & VERTEX_HAS_PREV) != 0u ? positions[v - 1u].xyz : p;
        t = baked_tangent(prev, next);
    }
    vec4 q = quat_identity();
    if (LOCAL_FRAME == 1u) {
        uvec2 f = frames[v];
        q = normalize(vec4(unpackSnorm2x16(f.x), unpackSnorm2x16(f.y)));
    }
    float t_fibre = m.shadow.x;
    uint stride = m.vertices.z;
    for (uint w = 0u; w < stride; ++w) {
        vec4 vis = vec4(1.0);
        for (uint j = 0u; j < 4u; ++j) {
            uint l = w * 4u + j;
            if (l >= frame.lights.x) break;
            LightSample ls = sample_light(frame.light[l], p);
            if (!ls.shadows) continue;  // the shade pass ignores it
            // Clamped: a negative reconstruction (ringing) means no crossings.
            vec3 wi = LOCAL_FRAME == 1u ? quat_rotate_inverse(q, ls.wi) : ls.wi;
            vis[j] = crossings_to_transmittance(max(baked_eval(BASIS, pc.size, pc.sharpness, c, wi, t), 0.0), t_fibre);
        }
        light_visibility[v * stride + w] = packUnorm4x8(vis);
    }
}
