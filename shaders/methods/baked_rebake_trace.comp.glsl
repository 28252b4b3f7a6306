#version 460
// baked_rebake_trace (methods/baked_sh_rebake.h): re-bakes `count` vertices of baked-sh
// (round-robin from `first`) against the segment grid of this frame, by the offline bake's
// rules (methods/bake/baked_sh_bake.h): the same `rays` stratified directions per vertex
// (baked_rebake.h), in the vertex's CURRENT frame when the bake is in a strand frame
// (LOCAL_FRAME: baked_sh_frames), projected on the same basis (SH, with the window's band
// factors); a ray counts fibre entries along its whole length before the first mesh hit (its
// own strand skipped, entries on consecutive segments of one strand counted once, mesh hits
// closer than the vertex's radius ignored), adds mesh_crossings on a mesh hit, and stores
// -miss_bias when it sees nothing. The coefficients overwrite the vertex's in `baked_sh`.
// One workgroup of 32 per vertex, the rays spread over its threads.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/baked_rebake_grid.glsl"
#include "methods/strand_frame.h"
layout(local_size_x = 32) in;
layout(constant_id = 0) const uint LOCAL_FRAME = 0;

layout(std430, binding = 0) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 1) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 2) readonly buffer MeshPositions { vec4 mesh_positions[]; };
layout(std430, binding = 3) readonly buffer MeshIndices { uint mesh_indices[]; };
layout(std430, binding = 4) buffer BakedRebakeGrid { RebakeGridGpu grid; };
layout(std430, binding = 5) readonly buffer BakedRebakeCells { uint cells[]; };
layout(std430, binding = 6) readonly buffer BakedRebakeRefs { uint refs[]; };
layout(std430, binding = 7) readonly buffer BakedRebakeStrand { uvec2 vertex_strand[]; };  // per vertex: its strand's first vertex, segment count
layout(std430, binding = 8) readonly buffer BakedShFrames { uvec2 frames[]; };  // LOCAL_FRAME only
layout(std430, binding = 9) buffer BakedSh { uint coeffs[]; };  // half floats, two per uint, low half first
layout(push_constant) uniform Push { RebakeTracePush pc; };

const float INF = 3.0e38;

// The ray's entry into the capsule of segment (a, b), radius r: the least entry t among the
// cylinder (its part between the end planes) and the two end spheres (a union of convex
// pieces, so its first entry is theirs); INF when it misses. The perpendicular distance
// comes from a cross product, not from |w|^2 - r^2, which cancels in float at fibre radii.
float capsule_entry(vec3 o, vec3 d, vec3 a, vec3 b, float r) {
    float t = INF;
    vec3 u = b - a;
    float L = length(u);
    vec3 w = o - a;
    if (L > 1e-12) {
        vec3 n = u / L;
        vec3 dp = d - dot(d, n) * n, wp = w - dot(w, n) * n;
        float A = dot(dp, dp);
        if (A > 1e-12) {
            vec3 c = cross(wp, dp);
            float dist2 = dot(c, c) / A;
            if (dist2 < r * r) {
                float tc = -dot(wp, dp) / A, half_chord = sqrt((r * r - dist2) / A);
                float te = tc - half_chord;
                float s = dot(w + te * d, n);
                if (s >= 0.0 && s <= L) t = te;
            }
        }
    }
    for (int e = 0; e < 2; ++e) {
        vec3 we = e == 0 ? w : o - b;
        vec3 c = cross(we, d);
        float dist2 = dot(c, c);
        if (dist2 < r * r) t = min(t, -dot(we, d) - sqrt(r * r - dist2));
    }
    return t;
}

// Entry t into segment s's capsule (vertex s and s + 1).
float segment_entry(vec3 o, vec3 d, uint s) {
    vec4 a = positions[s], b = positions[s + 1u];
    return capsule_entry(o, d, a.xyz, b.xyz, max(a.w, b.w));
}

// Two-sided ray-triangle distance (Moller and Trumbore 1997), INF on a miss.
float triangle_hit(vec3 o, vec3 d, uint t) {
    vec3 p0 = mesh_positions[mesh_indices[3u * t]].xyz, p1 = mesh_positions[mesh_indices[3u * t + 1u]].xyz,
         p2 = mesh_positions[mesh_indices[3u * t + 2u]].xyz;
    vec3 e1 = p1 - p0, e2 = p2 - p0, pv = cross(d, e2);
    float det = dot(e1, pv);
    if (abs(det) < 1e-20) return INF;
    float inv = 1.0 / det;
    vec3 tv = o - p0;
    float u = dot(tv, pv) * inv;
    if (u < 0.0 || u > 1.0) return INF;
    vec3 qv = cross(tv, e1);
    float v = dot(d, qv) * inv;
    if (v < 0.0 || u + v > 1.0) return INF;
    float h = dot(e2, qv) * inv;
    return h > 0.0 ? h : INF;
}

// Whether the ray's entry into segment s lies in [t0, t1) (and t > 0) and starts a run: a run
// of consecutive segments of one strand entered before `cutoff` is one crossing, counted at
// its first segment.
bool hair_entry(vec3 o, vec3 d, uint s, float t0, float t1, float cutoff) {
    float t = segment_entry(o, d, s);
    if (!(t > 0.0 && t >= t0 && t < t1)) return false;
    if ((vertex_flags[s] & VERTEX_HAS_PREV) != 0u) {
        float tp = segment_entry(o, d, s - 1u);
        if (tp > 0.0 && tp < cutoff) return false;
    }
    return true;
}

// What one ray sees, as the bake's ray_value: crossings (+ mesh_crossings on a mesh hit), or
// -miss_bias. Walks the grid cell by cell (Amanatides and Woo 1987); a hit is taken in the
// cell whose t-range holds it, so a reference listed in several cells counts once.
float trace_ray(RebakeLayout l, vec3 o, vec3 d, uvec2 own, float clearance) {
    // own: the ray's strand as (first segment, segment count); ref - own.x < own.y is one of them.
    vec3 rel = (o - l.lo) / l.cell;
    ivec3 c = clamp(ivec3(floor(rel)), ivec3(0), l.dims - 1);
    ivec3 stp;
    vec3 tmax, tdelta;
    for (int a = 0; a < 3; ++a) {
        if (d[a] > 0.0) {
            stp[a] = 1;
            tmax[a] = (float(c[a] + 1) - rel[a]) * l.cell / d[a];
            tdelta[a] = l.cell / d[a];
        } else if (d[a] < 0.0) {
            stp[a] = -1;
            tmax[a] = (float(c[a]) - rel[a]) * l.cell / d[a];
            tdelta[a] = -l.cell / d[a];
        } else {
            stp[a] = 0;
            tmax[a] = INF;
            tdelta[a] = INF;
        }
    }
    float t0 = 0.0, tmesh = INF;
    uint hair = 0u;
    for (;;) {
        float t1 = min(tmax.x, min(tmax.y, tmax.z));
        uint cell = rebake_cell_index(l, c);
        uint begin = cells[REBAKE_MAX_CELLS + cell], end = cells[REBAKE_MAX_CELLS + cell + 1u];
        // One walk over the cell's list counts the hair entries in its t-range and finds its
        // nearest mesh hit; only a cell with a mesh hit (the last one) is walked again, to
        // count just the entries before that hit.
        uint in_cell = 0u;
        for (uint k = begin; k < end; ++k) {
            uint ref = refs[k];
            if ((ref & REBAKE_REF_TRIANGLE) != 0u) {
                float t = triangle_hit(o, d, ref & ~REBAKE_REF_TRIANGLE);
                if (t > clearance && t >= t0 && t < t1) tmesh = min(tmesh, t);
            } else if (ref - own.x >= own.y && hair_entry(o, d, ref, t0, t1, INF)) {
                ++in_cell;
            }
        }
        if (tmesh < INF) {
            in_cell = 0u;
            for (uint k = begin; k < end; ++k) {
                uint ref = refs[k];
                if ((ref & REBAKE_REF_TRIANGLE) == 0u && ref - own.x >= own.y && hair_entry(o, d, ref, t0, tmesh, tmesh))
                    ++in_cell;
            }
        }
        hair += in_cell;
        if (tmesh < INF) break;
        int a = tmax.x < tmax.y ? (tmax.x < tmax.z ? 0 : 2) : (tmax.y < tmax.z ? 1 : 2);
        c[a] += stp[a];
        if (c[a] < 0 || c[a] >= l.dims[a]) break;
        t0 = t1;
        tmax[a] += tdelta[a];
    }
    if (hair == 0u && tmesh == INF) return -pc.miss_bias;
    return float(hair) + (tmesh < INF ? pc.mesh_crossings : 0.0);
}

// Real SH up to order 3 (sh_basis of methods/baked_sh_file.h, the same constants).
void sh_basis(uint order, vec3 d, out float y[9]) {
    for (uint k = 0u; k < 9u; ++k) y[k] = 0.0;
    y[0] = 0.282094792;
    if (order < 2u) return;
    y[1] = 0.488602512 * d.y;
    y[2] = 0.488602512 * d.z;
    y[3] = 0.488602512 * d.x;
    if (order < 3u) return;
    y[4] = 1.092548431 * d.x * d.y;
    y[5] = 1.092548431 * d.y * d.z;
    y[6] = 0.315391565 * (3.0 * d.z * d.z - 1.0);
    y[7] = 1.092548431 * d.x * d.z;
    y[8] = 0.546274215 * (d.x * d.x - d.y * d.y);
}

// Writes half h into slot i of the packed coefficients; a uint may hold halves of two
// vertices (odd coefficient counts), written by two workgroups: atomics keep the other half.
void store_half(uint i, float value) {
    uint h = packHalf2x16(vec2(value, 0.0)) & 0xffffu;
    uint shift = (i & 1u) * 16u;
    atomicAnd(coeffs[i >> 1], ~(0xffffu << shift));
    atomicOr(coeffs[i >> 1], h << shift);
}

shared float s_c[9][32];

void main() {
    uint lid = gl_LocalInvocationID.x;
    // A frame whose references overflowed the grid re-bakes nothing (counted once).
    if (grid.refs.x > grid.refs.y) {
        if (gl_WorkGroupID.x == 0u && lid == 0u) atomicAdd(grid.refs.z, 1u);
        return;
    }
    if (gl_WorkGroupID.x == 0u && lid == 0u) atomicAdd(grid.refs.w, 1u);
    RebakeLayout l = rebake_layout(grid);
    uint K = pc.order * pc.order;
    uint64_t seed = (uint64_t(pc.seed_hi) << 32) | uint64_t(pc.seed_lo);
    float weight = 4.0 * PI / float(pc.rays);
    for (uint j = gl_WorkGroupID.x; j < pc.count; j += gl_NumWorkGroups.x) {
        uint v = (pc.first + j) % pc.vertices;
        vec4 p = positions[v];
        uvec2 own = vertex_strand[v];
        vec4 q = quat_identity();
        if (LOCAL_FRAME == 1u) {
            uvec2 f = frames[v];
            q = normalize(vec4(unpackSnorm2x16(f.x), unpackSnorm2x16(f.y)));
        }
        float c[9];
        for (uint k = 0u; k < 9u; ++k) c[k] = 0.0;
        for (uint i = lid; i < pc.rays; i += 32u) {
            vec3 dl = rebake_direction(i, pc.rays, uint64_t(v), seed);
            vec3 dw = LOCAL_FRAME == 1u ? quat_rotate(q, dl) : dl;
            float f = trace_ray(l, p.xyz, dw, own, p.w);
            float y[9];
            sh_basis(pc.order, dl, y);
            for (uint k = 0u; k < 9u; ++k) c[k] += weight * f * y[k];
        }
        for (uint k = 0u; k < 9u; ++k) s_c[k][lid] = c[k];
        barrier();
        if (lid < K) {
            float sum = 0.0;
            for (uint m = 0u; m < 32u; ++m) sum += s_c[lid][m];
            float band = lid == 0u ? 1.0 : lid < 4u ? pc.window1 : pc.window2;
            store_half(v * K + lid, sum * band);
        }
        barrier();
    }
}
