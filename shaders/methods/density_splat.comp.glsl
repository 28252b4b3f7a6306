#version 460
// density pass, splat: every segment of one model deposits its projected fibre area
// (2 r l, times the strands it stands for under LOD) into the groom's grid, split into voxel-sized steps, each spread trilinearly
// over the 8 nearest voxel centres. Units: crossings per voxel length (2 r l / voxel^2)
// as fixed point (DENSITY_FIXED_SCALE); density_resolve turns them into floats.
// With MERGE a step's deposits wait in registers, and where the next step's 2x2x2 voxels
// overlap them (consecutive steps a voxel apart share 4 of 8) the two are added before one
// atomic; across segments too: a lane hands its last step's deposits to the next lane when
// that lane holds the strand's next segment, whose first step adds the overlapping ones. Each
// deposit is rounded to fixed point as before and integer sums do not depend on their order,
// so every voxel's value is the same to the bit, with fewer atomics.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_shuffle : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/density_grid.h"
layout(local_size_x = 128) in;
layout(constant_id = 0) const bool MERGE = true;

layout(std430, binding = 0) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 1) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 2) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 3) readonly buffer DensityGrids { DensityGridGpu grids[]; };
layout(std430, binding = 4) buffer Density { uint density[]; };
layout(push_constant) uniform Push { ModelPush pc; };

uint fixed_amount(float amount) { return uint(amount * DENSITY_FIXED_SCALE + 0.5); }

void deposit_fixed(DensityGridGpu g, ivec3 c, uint q) {
    if (q == 0u) return;
    if (any(lessThan(c, ivec3(0))) || any(greaterThanEqual(c, ivec3(g.dims_offset.xyz)))) return;  // outside: dropped
    uvec3 u = uvec3(c);
    atomicAdd(density[g.dims_offset.w + u.x + g.dims_offset.x * (u.y + g.dims_offset.y * u.z)], q);
}

ivec3 corner(int k) { return ivec3(k & 1, (k >> 1) & 1, k >> 2); }

// A segment's splat: voxel-sized steps from a to b, each over its 8 nearest voxel centres.
struct Segment {
    bool live;  // a finite segment of positive length and radius
    vec3 a, d;
    uint steps;
    float per_step;  // crossings a step deposits
};

Segment segment(ModelGpu m, DensityGridGpu g, uint v, bool exists) {
    Segment sg;
    sg.live = false;
    sg.steps = 0u;
    if (!exists || (vertex_flags[v] & VERTEX_HAS_NEXT) == 0u) return sg;
    vec4 a = positions[v], b = positions[v + 1];
    sg.a = a.xyz;
    sg.d = b.xyz - a.xyz;
    float len = length(sg.d);
    float radius = 0.5 * (a.w + b.w);
    if (!(len > 0.0) || !(radius > 0.0) || isinf(len)) return sg;  // degenerate or non-finite segment
    float voxel = g.origin_voxel.w;
    sg.live = true;
    sg.steps = uint(clamp(ceil(len / voxel), 1.0, 4096.0));
    // Under LOD a drawn strand stands for total / kept strands (lod.x = sqrt of that, the
    // radius scale): its crossings count that many times, so the density stays an unbiased
    // estimate of the whole groom's (the authored radius is splatted, not the widened one).
    float stands_for = m.lod.x > 0.0 ? m.lod.x * m.lod.x : 1.0;
    sg.per_step = stands_for * 2.0 * radius * (len / float(sg.steps)) / (voxel * voxel);
    return sg;
}

// Step s's lower voxel corner and its 8 fixed-point deposits.
ivec3 step_voxels(DensityGridGpu g, Segment sg, uint s, out uint q[8]) {
    vec3 p = sg.a + sg.d * ((float(s) + 0.5) / float(sg.steps));
    vec3 u = (p - g.origin_voxel.xyz) / g.origin_voxel.w - 0.5;
    vec3 fl = floor(u);
    vec3 f = u - fl;
    for (int k = 0; k < 8; ++k) {
        vec3 w3 = mix(1.0 - f, f, vec3(corner(k)));
        q[k] = fixed_amount(sg.per_step * w3.x * w3.y * w3.z);
    }
    return ivec3(fl);
}

// Corner k of a step at `from` as a corner index of the step at `to`, or -1 where it is none.
int corner_at(ivec3 from, int k, ivec3 to) {
    ivec3 o = from + corner(k) - to;
    return all(greaterThanEqual(o, ivec3(0))) && all(lessThanEqual(o, ivec3(1))) ? o.x + 2 * o.y + 4 * o.z : -1;
}

void splat_separate(DensityGridGpu g, Segment sg) {
    for (uint s = 0u; s < sg.steps; ++s) {
        uint q[8];
        ivec3 c = step_voxels(g, sg, s, q);
        for (int k = 0; k < 8; ++k) deposit_fixed(g, c + corner(k), q[k]);
    }
}

void main() {
    ModelGpu m = models[pc.model];
    uint i = gl_GlobalInvocationID.x;
    DensityGridGpu g = grids[m.vertices.w];
    uint v = m.vertices.x + i;
    Segment sg = segment(m, g, v, i < m.vertices.y);
    if (!MERGE) {
        if (sg.live) splat_separate(g, sg);
        return;
    }
    // Every lane runs to the shuffles below (no early return): front holds what the first
    // step leaves unmerged (at front_at), held the last step's deposits (at held_at).
    uint front[8], held[8];
    ivec3 front_at = ivec3(0), held_at = ivec3(0);
    for (int k = 0; k < 8; ++k) { front[k] = 0u; held[k] = 0u; }
    for (uint s = 0u; s < sg.steps; ++s) {
        uint q[8];
        ivec3 c = step_voxels(g, sg, s, q);
        if (s == 0u) front_at = c;
        else
            for (int k = 0; k < 8; ++k) {  // the last step's deposits: into this step's, or flushed
                int j = corner_at(held_at, k, c);
                if (j >= 0)
                    for (int t = 0; t < 8; ++t) q[t] += t == j ? held[k] : 0u;  // constant indices: registers
                else if (s == 1u)
                    front[k] = held[k];  // the first step's: the previous segment may add to them
                else
                    deposit_fixed(g, held_at + corner(k), held[k]);
            }
        for (int k = 0; k < 8; ++k) held[k] = q[k];
        held_at = c;
    }
    // The previous lane's last step, if it holds this strand's previous segment, joins this
    // segment's first step; this lane keeps what the next lane's first step does not take.
    uint lane = gl_SubgroupInvocationID;
    uint up = lane > 0u ? lane - 1u : 0u, down = min(lane + 1u, gl_SubgroupSize - 1u);
    uint prev_v = subgroupShuffle(v, up), next_v = subgroupShuffle(v, down);
    bool prev_live = subgroupShuffle(sg.live, up), next_live = subgroupShuffle(sg.live, down);
    ivec3 prev_held_at = subgroupShuffle(held_at, up), next_front_at = subgroupShuffle(front_at, down);
    bool linked_prev = sg.live && lane > 0u && prev_live && prev_v + 1u == v;
    bool linked_next = sg.live && lane + 1u < gl_SubgroupSize && next_live && next_v == v + 1u;
    for (int k = 0; k < 8; ++k) {
        uint from_prev = subgroupShuffle(held[k], up);
        int j = corner_at(prev_held_at, k, front_at);
        if (linked_prev && j >= 0)  // the previous lane skips exactly these (linked_next there)
            for (int t = 0; t < 8; ++t) front[t] += t == j ? from_prev : 0u;
    }
    if (!sg.live) return;
    // With one step the first step is the last: its deposits are in held, front has only the
    // previous lane's; the ones the next lane does not take join them in one atomic.
    for (int k = 0; k < 8; ++k) {
        if (linked_next && corner_at(held_at, k, next_front_at) >= 0) continue;  // the next lane adds it
        if (sg.steps == 1u) {
            for (int t = 0; t < 8; ++t) front[t] += t == k ? held[k] : 0u;
        } else {
            deposit_fixed(g, held_at + corner(k), held[k]);
        }
    }
    for (int k = 0; k < 8; ++k) deposit_fixed(g, front_at + corner(k), front[k]);
}
