#version 460
// density pass, splat: every segment of one model deposits its projected fibre area
// (2 r l, times the strands it stands for under LOD) into the groom's grid, split into voxel-sized steps, each spread trilinearly
// over the 8 nearest voxel centres. Units: crossings per voxel length (2 r l / voxel^2)
// as fixed point (DENSITY_FIXED_SCALE); density_resolve turns them into floats.
// With MERGE a step's deposits wait in registers, and where the next step's 2x2x2 voxels
// overlap them (consecutive steps a voxel apart share 4 of 8) the two are added before one
// atomic: each deposit is rounded to fixed point as before and integer sums do not depend on
// their order, so every voxel's value is the same to the bit, with fewer atomics.
#extension GL_GOOGLE_include_directive : require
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

void main() {
    ModelGpu m = models[pc.model];
    uint i = gl_GlobalInvocationID.x;
    if (i >= m.vertices.y) return;
    uint v = m.vertices.x + i;
    if ((vertex_flags[v] & VERTEX_HAS_NEXT) == 0u) return;
    DensityGridGpu g = grids[m.vertices.w];
    vec4 a = positions[v], b = positions[v + 1];
    vec3 d = b.xyz - a.xyz;
    float len = length(d);
    float radius = 0.5 * (a.w + b.w);
    if (!(len > 0.0) || !(radius > 0.0) || isinf(len)) return;  // degenerate or non-finite segment
    float voxel = g.origin_voxel.w;
    uint steps = uint(clamp(ceil(len / voxel), 1.0, 4096.0));
    // Under LOD a drawn strand stands for total / kept strands (lod.x = sqrt of that, the
    // radius scale): its crossings count that many times, so the density stays an unbiased
    // estimate of the whole groom's (the authored radius is splatted, not the widened one).
    float stands_for = m.lod.x > 0.0 ? m.lod.x * m.lod.x : 1.0;
    float per_step = stands_for * 2.0 * radius * (len / float(steps)) / (voxel * voxel);
    uint held[8];  // MERGE: the previous step's deposits at held_at + corner(k), not yet added
    ivec3 held_at = ivec3(0);
    for (uint s = 0u; s < steps; ++s) {
        vec3 p = a.xyz + d * ((float(s) + 0.5) / float(steps));
        vec3 u = (p - g.origin_voxel.xyz) / voxel - 0.5;
        vec3 fl = floor(u);
        vec3 f = u - fl;
        ivec3 c = ivec3(fl);
        uint q[8];
        for (int k = 0; k < 8; ++k) {
            vec3 w3 = mix(1.0 - f, f, vec3(corner(k)));
            q[k] = fixed_amount(per_step * w3.x * w3.y * w3.z);
        }
        if (!MERGE) {
            for (int k = 0; k < 8; ++k) deposit_fixed(g, c + corner(k), q[k]);
            continue;
        }
        if (s > 0u) {
            // A held deposit at corner o of the last step lands on corner o - shift of this one.
            ivec3 shift = c - held_at;
            for (int k = 0; k < 8; ++k) {
                ivec3 o = corner(k) - shift;
                if (all(greaterThanEqual(o, ivec3(0))) && all(lessThanEqual(o, ivec3(1)))) {
                    int j = o.x + 2 * o.y + 4 * o.z;
                    for (int i = 0; i < 8; ++i) q[i] += i == j ? held[k] : 0u;  // constant indices: registers
                } else {
                    deposit_fixed(g, held_at + corner(k), held[k]);
                }
            }
        }
        for (int k = 0; k < 8; ++k) held[k] = q[k];
        held_at = c;
    }
    if (MERGE)
        for (int k = 0; k < 8; ++k) deposit_fixed(g, held_at + corner(k), held[k]);
}
