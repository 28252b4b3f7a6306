#version 460
// baked_sh_visibility: per vertex and light, the baked number of fibre crossings n in the
// light's direction from the vertex's clamped SH (methods/baked_sh.h), as t^n in
// `light_visibility` (4 x unorm8 per uint). One dispatch per model.
// With LOCAL_FRAME the coefficients are in the vertex's local frame (strand_frame.h) and the
// light direction is rotated into that frame before the evaluation. That is the same as
// rotating the SH into world space (SH rotation commutes with evaluation:
// sum_k (D(R) c)_k Y_k(w) = sum_k c_k Y_k(R^T w)), and cheaper: one quaternion rotation per
// light, against building and applying the per-band rotation matrices (1 + 9 + 25 terms at
// order 3) per vertex.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/lights.glsl"
#include "methods/strand_frame.h"
layout(local_size_x = 128) in;
layout(constant_id = 0) const uint LOCAL_FRAME = 0;  // 1: the bake's frame is not world (BakedSh::frame != 0)

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 3) readonly buffer Coeffs { uint coeffs[]; };  // half floats, two per uint, low half first
layout(std430, binding = 4) writeonly buffer Visibility { uint light_visibility[]; };
layout(std430, binding = 5) readonly buffer Frames { uvec2 frames[]; };  // baked_sh_frames (LOCAL_FRAME only)
layout(push_constant) uniform Push { uint model; uint order; } pc;

float coeff(uint i) {
    vec2 h = unpackHalf2x16(coeffs[i >> 1]);
    return (i & 1u) == 0u ? h.x : h.y;
}

// Real SH up to order 3 (the same polynomials as sh_basis in methods/baked_sh_file.cpp).
float sh_eval(float c[9], uint order, vec3 d) {
    float n = 0.282094792 * c[0];
    if (order >= 2u) n += 0.488602512 * (c[1] * d.y + c[2] * d.z + c[3] * d.x);
    if (order >= 3u)
        n += 1.092548431 * (c[4] * d.x * d.y + c[5] * d.y * d.z + c[7] * d.x * d.z) +
             0.315391565 * c[6] * (3.0 * d.z * d.z - 1.0) + 0.546274215 * c[8] * (d.x * d.x - d.y * d.y);
    return n;
}

void main() {
    ModelGpu m = models[pc.model];
    uint i = gl_GlobalInvocationID.x;
    if (i >= m.vertices.y) return;
    uint v = m.vertices.x + i;
    uint count = pc.order * pc.order;
    float c[9] = float[9](0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (uint k = 0u; k < count; ++k) c[k] = coeff(v * count + k);
    vec3 p = positions[v].xyz;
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
            // Clamped SH: a negative reconstruction (ringing) means no crossings.
            vec3 wi = LOCAL_FRAME == 1u ? quat_rotate_inverse(q, ls.wi) : ls.wi;
            vis[j] = crossings_to_transmittance(max(sh_eval(c, pc.order, wi), 0.0), t_fibre);
        }
        light_visibility[v * stride + w] = packUnorm4x8(vis);
    }
}
