#version 460
// mesh_raster: the head and body meshes into a 64-bit visibility buffer
// (linear view depth bits << 32 | triangle), one workgroup per triangle: its 64 lanes share
// the triangle's bounding box, so a large triangle no longer holds a warp on one lane's serial
// loop (one thread per triangle took 0.198 ms on hero on an H100). atomicMin makes the
// result independent of the order.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_int64 : require
#include "shared/common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer MeshPositions { vec4 mesh_positions[]; };
layout(std430, binding = 2) readonly buffer MeshIndices { uint mesh_indices[]; };
layout(std430, binding = 3) buffer MeshVis { uint64_t mesh_vis[]; };

void main() {
    // Groups beyond the 65535 of one dimension continue in y.
    uint t = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    if (t >= frame.lights.y) return;
    vec3 sp[3];
    float inv_z[3];
    for (int k = 0; k < 3; ++k) {
        vec3 p = mesh_positions[mesh_indices[3 * t + k]].xyz;
        vec4 c = frame.view_proj * vec4(p, 1.0);
        float z = view_depth(frame.view, p);
        // No near-plane clipping: meshes stay in front of the camera. The test is relative
        // (|ndc| <= 1e6), not a fixed w threshold, which dropped a micrometre-sized scene.
        if (!(c.w > 0.0) || z <= 0.0 || any(greaterThan(abs(c.xy), vec2(1e6 * c.w)))) return;
        sp[k] = vec3((c.xy / c.w * 0.5 + 0.5) * vec2(frame.screen.xy), 0.0);
        inv_z[k] = 1.0 / z;
    }
    float area = (sp[1].x - sp[0].x) * (sp[2].y - sp[0].y) - (sp[1].y - sp[0].y) * (sp[2].x - sp[0].x);
    if (abs(area) < 1e-12) return;
    ivec2 lo = ivec2(max(floor(min(sp[0].xy, min(sp[1].xy, sp[2].xy))), vec2(0.0)));
    ivec2 hi = ivec2(min(ceil(max(sp[0].xy, max(sp[1].xy, sp[2].xy))), vec2(frame.screen.xy) - 1.0));
    if (hi.x < lo.x || hi.y < lo.y) return;
    const uint w = uint(hi.x - lo.x + 1), n = w * uint(hi.y - lo.y + 1);
    for (uint i = gl_LocalInvocationID.x; i < n; i += gl_WorkGroupSize.x) {
        const int x = lo.x + int(i % w), y = lo.y + int(i / w);
        vec2 q = vec2(x, y) + 0.5;
        float w0 = ((sp[2].x - sp[1].x) * (q.y - sp[1].y) - (sp[2].y - sp[1].y) * (q.x - sp[1].x)) / area;
        float w1 = ((sp[0].x - sp[2].x) * (q.y - sp[2].y) - (sp[0].y - sp[2].y) * (q.x - sp[2].x)) / area;
        float w2 = 1.0 - w0 - w1;
        if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
        float z = 1.0 / (w0 * inv_z[0] + w1 * inv_z[1] + w2 * inv_z[2]);  // perspective-correct
        uint64_t key = (uint64_t(floatBitsToUint(z)) << 32) | uint64_t(t);
        atomicMin(mesh_vis[y * frame.screen.x + x], key);
    }
}
