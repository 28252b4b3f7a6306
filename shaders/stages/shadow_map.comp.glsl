#version 460
// shadow_map: the shadow-casting geometry into one orthographic depth map per shadow-casting
// directional light (shaders/shared/shadow_map.h), one thread per (triangle, map): mesh
// triangles (both sides) into layer 0, the hair's shadow-proxy triangles into layer 1, where
// only the faces turned away from the light are drawn (the talk's proxy "with inverted
// faces"): the layer keeps the depth where light leaves the proxy. Texel centres inside the
// triangle (edges inclusive: a texel on a shared edge takes the nearer depth of both).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/shadow_map.h"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer ShadowFrame { ShadowFrameGpu shadow_frame[]; };
layout(std430, binding = 1) readonly buffer MeshPositions { vec4 mesh_positions[]; };
layout(std430, binding = 2) readonly buffer MeshIndices { uint mesh_indices[]; };
layout(std430, binding = 3) readonly buffer ShadowProxyPositions { vec4 proxy_positions[]; };
layout(std430, binding = 4) readonly buffer ShadowProxyIndices { uint proxy_indices[]; };
layout(std430, binding = 5) buffer ShadowDepth { uint shadow_depth[]; };

void main() {
    uint t = gl_GlobalInvocationID.x, map = gl_GlobalInvocationID.y;
    uvec4 counts = shadow_frame[0].counts;
    if (map >= counts.x || t >= counts.y + counts.z) return;
    ShadowMapGpu m = shadow_frame[0].map[map];
    bool proxy = t >= counts.y;
    vec3 p[3];
    for (int k = 0; k < 3; ++k)
        p[k] = proxy ? proxy_positions[proxy_indices[3 * (t - counts.y) + k]].xyz : mesh_positions[mesh_indices[3 * t + k]].xyz;
    if (proxy && !(dot(cross(p[1] - p[0], p[2] - p[0]), m.direction.xyz) > 0.0)) return;
    uint res = m.info.x;
    vec3 q[3];
    for (int k = 0; k < 3; ++k) {
        q[k] = (m.light_clip * vec4(p[k], 1.0)).xyz;
        q[k].xy *= float(res);
    }
    float area = (q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[1].y - q[0].y) * (q[2].x - q[0].x);
    if (!(abs(area) > 1e-12)) return;
    ivec2 lo = ivec2(max(floor(min(q[0].xy, min(q[1].xy, q[2].xy))), vec2(0.0)));
    ivec2 hi = ivec2(min(ceil(max(q[0].xy, max(q[1].xy, q[2].xy))), vec2(float(res) - 1.0)));
    uint base = (map * SHADOW_LAYERS + (proxy ? 1u : 0u)) * res * res;
    for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x) {
            vec2 c = vec2(x, y) + 0.5;
            float w0 = ((q[2].x - q[1].x) * (c.y - q[1].y) - (q[2].y - q[1].y) * (c.x - q[1].x)) / area;
            float w1 = ((q[0].x - q[2].x) * (c.y - q[2].y) - (q[0].y - q[2].y) * (c.x - q[2].x)) / area;
            float w2 = 1.0 - w0 - w1;
            if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
            // Orthographic: depth is affine in the map's plane.
            float z = clamp(w0 * q[0].z + w1 * q[1].z + w2 * q[2].z, 0.0, 1.0);
            atomicMin(shadow_depth[base + uint(y) * res + uint(x)], floatBitsToUint(z));
        }
}
