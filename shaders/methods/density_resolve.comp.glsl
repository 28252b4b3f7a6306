#version 460
// density pass, resolve: fixed-point crossings per voxel length -> float density
// (projected area per unit volume, 1 / scene unit), in place, for one grid; with MARK a
// non-zero voxel marks every occupancy brick whose samples can read it (methods/density_grid.h).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/density_grid.h"
layout(local_size_x = 256) in;
layout(constant_id = 0) const bool MARK = false;  // empty_skip's bricks (density_occupancy unbound without)

layout(std430, binding = 0) readonly buffer DensityGrids { DensityGridGpu grids[]; };
layout(std430, binding = 1) buffer Density { uint density[]; };
// Cleared by the pass; every writer stores 1, so concurrent stores agree.
layout(std430, binding = 2) buffer DensityOccupancy { uint density_occupancy[]; };
layout(push_constant) uniform Push { DensityResolvePush pc; };

// Voxel x is read by samples of bricks b with DENSITY_BRICK b - 1 <= x <= DENSITY_BRICK (b + 1):
// its own, and the previous (next) one where it starts (ends) a brick.
uvec2 bricks_reading(uint x, uint bricks) {
    return uvec2(x > 0u ? (x - 1u) / DENSITY_BRICK : 0u, min((x + 1u) / DENSITY_BRICK, bricks - 1u));
}

void main() {
    DensityGridGpu g = grids[pc.grid];
    uvec3 dims = g.dims_offset.xyz;
    uint n = dims.x * dims.y * dims.z;
    uvec3 nb = (dims + DENSITY_BRICK - 1u) / DENSITY_BRICK;
    float scale = 1.0 / (DENSITY_FIXED_SCALE * g.origin_voxel.w);
    // Grid-stride loop: 256^3 voxels exceed the 65535 workgroups one dimension allows.
    for (uint i = gl_GlobalInvocationID.x; i < n; i += gl_NumWorkGroups.x * gl_WorkGroupSize.x) {
        uint idx = g.dims_offset.w + i;
        uint fixed_value = density[idx];
        density[idx] = floatBitsToUint(float(fixed_value) * scale);
        if (!MARK || fixed_value == 0u) continue;
        uvec3 c = uvec3(i % dims.x, (i / dims.x) % dims.y, i / (dims.x * dims.y));
        uvec2 bx = bricks_reading(c.x, nb.x), by = bricks_reading(c.y, nb.y), bz = bricks_reading(c.z, nb.z);
        for (uint z = bz.x; z <= bz.y; ++z)
            for (uint y = by.x; y <= by.y; ++y)
                for (uint x = bx.x; x <= bx.y; ++x) {
                    uint b = g.atlas_origin.w + x + nb.x * (y + nb.y * z);
                    if (density_occupancy[b] == 0u) density_occupancy[b] = 1u;
                }
    }
}
