#version 460
// baked_rebake_bounds (first dispatch of the re-bake grid, methods/baked_sh_rebake_grid.h):
// the bounds of every CURRENT hair vertex (padded by its radius) and mesh vertex, reduced per
// workgroup in shared memory, then one atomicMin/Max per axis into the grid header (cleared
// to empty bounds before). The grid is laid out from them (baked_rebake_grid.glsl).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/baked_rebake_grid.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 1) readonly buffer MeshPositions { vec4 mesh_positions[]; };
layout(std430, binding = 2) buffer BakedRebakeGrid { RebakeGridGpu grid; };
layout(push_constant) uniform Push { RebakeBoundsPush pc; };

shared vec3 s_lo[64];
shared vec3 s_hi[64];

void main() {
    uint i = gl_GlobalInvocationID.x, lid = gl_LocalInvocationID.x;
    vec3 lo = vec3(3.0e38), hi = vec3(-3.0e38);
    if (i < pc.vertices) {
        vec4 p = positions[i];
        lo = p.xyz - p.w;
        hi = p.xyz + p.w;
    } else if (i < pc.vertices + pc.mesh_vertices) {
        lo = hi = mesh_positions[i - pc.vertices].xyz;
    }
    s_lo[lid] = lo;
    s_hi[lid] = hi;
    barrier();
    for (uint s = 32u; s > 0u; s >>= 1u) {
        if (lid < s) {
            s_lo[lid] = min(s_lo[lid], s_lo[lid + s]);
            s_hi[lid] = max(s_hi[lid], s_hi[lid + s]);
        }
        barrier();
    }
    if (lid == 0u && s_lo[0].x <= s_hi[0].x) {
        for (int a = 0; a < 3; ++a) {
            atomicMin(grid.lo[a], rebake_float_key(floatBitsToUint(s_lo[0][a])));
            atomicMax(grid.hi[a], rebake_float_key(floatBitsToUint(s_hi[0][a])));
        }
    }
}
