#version 460
// density pass, empty distance: per occupancy brick of one grid, 0 where it is marked
// (methods/density_grid.h), else its Chebyshev distance in bricks to the nearest marked brick,
// at most DENSITY_EMPTY_MAX: every brick closer than that to it is empty, so a march may skip
// the box of bricks within distance - 1 in one step (methods/density_sample.glsl).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/density_grid.h"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer DensityGrids { DensityGridGpu grids[]; };
layout(std430, binding = 1) readonly buffer DensityOccupancy { uint density_occupancy[]; };
layout(std430, binding = 2) writeonly buffer DensityEmpty { uint density_empty[]; };
layout(push_constant) uniform Push { DensityResolvePush pc; };

void main() {
    DensityGridGpu g = grids[pc.grid];
    ivec3 nb = ivec3((g.dims_offset.xyz + DENSITY_BRICK - 1u) / DENSITY_BRICK);
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(nb.x * nb.y * nb.z)) return;
    ivec3 b = ivec3(int(i) % nb.x, (int(i) / nb.x) % nb.y, int(i) / (nb.x * nb.y));
    const int R = int(DENSITY_EMPTY_MAX) - 1;  // farther marks do not shorten the distance
    ivec3 lo = max(b - R, ivec3(0)), hi = min(b + R, nb - 1);
    uint d = DENSITY_EMPTY_MAX;
    for (int z = lo.z; z <= hi.z; ++z)
        for (int y = lo.y; y <= hi.y; ++y)
            for (int x = lo.x; x <= hi.x; ++x) {
                ivec3 o = ivec3(x, y, z);
                if (density_occupancy[g.atlas_origin.w + uint(x + nb.x * (y + nb.y * z))] != 0u) {
                    ivec3 a = abs(o - b);
                    d = min(d, uint(max(a.x, max(a.y, a.z))));
                }
            }
    density_empty[g.atlas_origin.w + i] = d;
}
