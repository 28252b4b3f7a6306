#version 460
// density pass, resolve: fixed-point crossings per voxel length -> float density
// (projected area per unit volume, 1 / scene unit), in place, for one grid.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/density_grid.h"
layout(local_size_x = 256) in;

layout(std430, binding = 0) readonly buffer DensityGrids { DensityGridGpu grids[]; };
layout(std430, binding = 1) buffer Density { uint density[]; };
layout(push_constant) uniform Push { DensityResolvePush pc; };

void main() {
    DensityGridGpu g = grids[pc.grid];
    uint n = g.dims_offset.x * g.dims_offset.y * g.dims_offset.z;
    float scale = 1.0 / (DENSITY_FIXED_SCALE * g.origin_voxel.w);
    // Grid-stride loop: 256^3 voxels exceed the 65535 workgroups one dimension allows.
    for (uint i = gl_GlobalInvocationID.x; i < n; i += gl_NumWorkGroups.x * gl_WorkGroupSize.x) {
        uint idx = g.dims_offset.w + i;
        density[idx] = floatBitsToUint(float(density[idx]) * scale);
    }
}
