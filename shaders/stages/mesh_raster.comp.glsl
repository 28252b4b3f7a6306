#version 460
// mesh_raster: the head and body meshes into a 64-bit visibility buffer
// (linear view depth bits << 32 | triangle). A workgroup takes 64 triangles and flattens
// their bounding boxes into one list of pixels that its 64 lanes share: a large triangle no
// longer holds a warp on one lane's serial loop (one thread per triangle: 0.199 ms on hero on
// an H100), and small ones (the crowd) do not leave lanes idle (one workgroup per triangle:
// 0.084 ms vs 0.070 on the crowd). atomicMin makes the result independent of the order.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_int64 : require
#include "shared/common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer MeshPositions { vec4 mesh_positions[]; };
layout(std430, binding = 2) readonly buffer MeshIndices { uint mesh_indices[]; };
layout(std430, binding = 3) buffer MeshVis { uint64_t mesh_vis[]; };

// Per triangle of the group: screen positions, 1 / view depth, signed area, box origin and width.
shared vec2 s_sp[64][3];
shared vec3 s_inv_z[64];
shared float s_area[64];
shared ivec2 s_lo[64];
shared uint s_w[64];
shared uint s_start[64];  // exclusive prefix sum of the boxes' pixel counts
shared uint s_scan[2][64];

// The triangle's box in pixels (0 when it is culled or degenerate), its set-up in shared memory.
uint setup_triangle(uint lane, uint t) {
    if (t >= frame.lights.y) return 0u;
    vec3 sp[3];
    float inv_z[3];
    for (int k = 0; k < 3; ++k) {
        vec3 p = mesh_positions[mesh_indices[3 * t + k]].xyz;
        vec4 c = frame.view_proj * vec4(p, 1.0);
        float z = view_depth(frame.view, p);
        // No near-plane clipping: meshes stay in front of the camera. The test is relative
        // (|ndc| <= 1e6), not a fixed w threshold, which dropped a micrometre-sized scene.
        if (!(c.w > 0.0) || z <= 0.0 || any(greaterThan(abs(c.xy), vec2(1e6 * c.w)))) return 0u;
        sp[k] = vec3((c.xy / c.w * 0.5 + 0.5) * vec2(frame.screen.xy), 0.0);
        inv_z[k] = 1.0 / z;
    }
    float area = (sp[1].x - sp[0].x) * (sp[2].y - sp[0].y) - (sp[1].y - sp[0].y) * (sp[2].x - sp[0].x);
    if (abs(area) < 1e-12) return 0u;
    ivec2 lo = ivec2(max(floor(min(sp[0].xy, min(sp[1].xy, sp[2].xy))), vec2(0.0)));
    ivec2 hi = ivec2(min(ceil(max(sp[0].xy, max(sp[1].xy, sp[2].xy))), vec2(frame.screen.xy) - 1.0));
    if (hi.x < lo.x || hi.y < lo.y) return 0u;
    for (int k = 0; k < 3; ++k) s_sp[lane][k] = sp[k].xy;
    s_inv_z[lane] = vec3(inv_z[0], inv_z[1], inv_z[2]);
    s_area[lane] = area;
    s_lo[lane] = lo;
    s_w[lane] = uint(hi.x - lo.x + 1);
    return uint(hi.x - lo.x + 1) * uint(hi.y - lo.y + 1);
}

void main() {
    const uint lane = gl_LocalInvocationID.x;
    // Groups beyond the 65535 of one dimension continue in y.
    const uint first = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 64u;
    const uint count = setup_triangle(lane, first + lane);
    // Inclusive scan of the counts (Hillis-Steele over the 64 lanes), then exclusive starts.
    s_scan[0][lane] = count;
    barrier();
    uint src = 0u;
    for (uint d = 1u; d < 64u; d <<= 1) {
        uint v = s_scan[src][lane];
        if (lane >= d) v += s_scan[src][lane - d];
        s_scan[1u - src][lane] = v;
        src = 1u - src;
        barrier();
    }
    s_start[lane] = s_scan[src][lane] - count;
    const uint total = s_scan[src][63];
    barrier();
    for (uint i = lane; i < total; i += gl_WorkGroupSize.x) {
        // The last triangle whose pixels start at or before i (empty ones share the next start).
        uint k = 0u;
        for (uint step = 32u; step > 0u; step >>= 1)
            if (s_start[k + step] <= i) k += step;
        const uint local = i - s_start[k], w = s_w[k];
        const int x = s_lo[k].x + int(local % w), y = s_lo[k].y + int(local / w);
        const vec2 sp0 = s_sp[k][0], sp1 = s_sp[k][1], sp2 = s_sp[k][2];
        const float area = s_area[k];
        vec2 q = vec2(x, y) + 0.5;
        float w0 = ((sp2.x - sp1.x) * (q.y - sp1.y) - (sp2.y - sp1.y) * (q.x - sp1.x)) / area;
        float w1 = ((sp0.x - sp2.x) * (q.y - sp2.y) - (sp0.y - sp2.y) * (q.x - sp2.x)) / area;
        float w2 = 1.0 - w0 - w1;
        if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
        const vec3 iz = s_inv_z[k];
        float z = 1.0 / (w0 * iz.x + w1 * iz.y + w2 * iz.z);  // perspective-correct
        uint64_t key = (uint64_t(floatBitsToUint(z)) << 32) | uint64_t(first + k);
        atomicMin(mesh_vis[y * frame.screen.x + x], key);
    }
}
