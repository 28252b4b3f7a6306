#version 460
// density pass, splat: every segment of one model deposits its projected fibre area
// (2 r l, times the strands it stands for under LOD) into the groom's grid, split into voxel-sized steps, each spread trilinearly
// over the 8 nearest voxel centres. Units: crossings per voxel length (2 r l / voxel^2)
// as fixed point (DENSITY_FIXED_SCALE); density_resolve turns them into floats.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/density_grid.h"
layout(local_size_x = 128) in;

layout(std430, binding = 0) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 1) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 2) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 3) readonly buffer DensityGrids { DensityGridGpu grids[]; };
layout(std430, binding = 4) buffer Density { uint density[]; };
layout(push_constant) uniform Push { ModelPush pc; };

void deposit(DensityGridGpu g, ivec3 c, float amount) {
    if (any(lessThan(c, ivec3(0))) || any(greaterThanEqual(c, ivec3(g.dims_offset.xyz)))) return;  // outside: dropped
    uint q = uint(amount * DENSITY_FIXED_SCALE + 0.5);
    if (q == 0u) return;
    uvec3 u = uvec3(c);
    atomicAdd(density[g.dims_offset.w + u.x + g.dims_offset.x * (u.y + g.dims_offset.y * u.z)], q);
}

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
    for (uint s = 0u; s < steps; ++s) {
        vec3 p = a.xyz + d * ((float(s) + 0.5) / float(steps));
        vec3 u = (p - g.origin_voxel.xyz) / voxel - 0.5;
        vec3 fl = floor(u);
        vec3 f = u - fl;
        ivec3 c = ivec3(fl);
        for (int k = 0; k < 8; ++k) {
            ivec3 o = ivec3(k & 1, (k >> 1) & 1, k >> 2);
            vec3 w3 = mix(1.0 - f, f, vec3(o));
            deposit(g, c + o, per_step * w3.x * w3.y * w3.z);
        }
    }
}
