// The density volume shared by C++ (methods/density_volume.h) and GLSL: one grid per
// groom, concatenated in the buffer `density` (one float per voxel after the `density`
// pass), described by `density_grids` (one DensityGridGpu per groom, in groom order).
// Voxel (i, j, k) of grid g is density[offset + i + nx * (j + ny * k)]; its centre is at
// origin + (ijk + 0.5) * voxel. The value is fibre projected area per unit volume (1 /
// scene unit), so integrating it along a ray gives the expected number of fibre crossings.
// volume-raymarch may also copy the grids into one 3D image, `density_atlas`, for the
// texture unit's trilinear filter: stacked along z with a slice of zeros between grids
// (so filtering never blends two grids), narrower grids padded with zeros.
// The density pass also marks, per brick of DENSITY_BRICK^3 voxels, whether any sample taken
// in it can be non-zero (`density_occupancy`, one uint per brick, x fastest, each grid's
// bricks from atlas_origin.w): a trilinear sample at voxel coordinate v (centres at i + 0.5)
// reads voxels floor(v - 0.5) and the next, so a sample within half a voxel of brick b reads
// only voxels DENSITY_BRICK b - 1 .. DENSITY_BRICK (b + 1), and the brick is marked when one
// of those is non-zero. A march may skip every sample in an unmarked brick: each is exactly 0.
// `density_empty` (one uint per brick, laid out alike) holds each brick's Chebyshev distance in
// bricks to the nearest marked one (0: marked; at most DENSITY_EMPTY_MAX).
#ifndef STRANDLAB_DENSITY_GRID_H
#define STRANDLAB_DENSITY_GRID_H
#include "shared/prelude.h"

SL_NAMESPACE_BEGIN

SL_CONST uint DENSITY_MAX_RESOLUTION = 256;  // voxels along the longest axis (256^3 floats = 64 MiB)
// The splat accumulates crossings per voxel length (2 r l / voxel^2, dimensionless) as
// 32-bit fixed point with this scale: 3.8e-6 resolution, wraps above 16384 per voxel
// (fibres filling a voxel give about 1.3 voxel / r, i.e. a few hundred at most).
SL_CONST float DENSITY_FIXED_SCALE = 262144.0;
// Voxels along a side of an occupancy brick: 8 leaves a march of 32 steps a few samples per
// occupied brick (one test a brick) and 4096 bricks in a 128^3 grid.
SL_CONST uint DENSITY_BRICK = 8;
// The largest distance `density_empty` holds (in bricks): a march skips at most a box of
// 2 DENSITY_EMPTY_MAX - 1 bricks a side in one step.
SL_CONST uint DENSITY_EMPTY_MAX = 4;

struct DensityGridGpu {
    vec4 origin_voxel;   // xyz: world position of the corner of voxel (0,0,0); w: voxel size
    uvec4 dims_offset;   // xyz: voxels per axis; w: first voxel of the grid in `density`
    uvec4 atlas_origin;  // xyz: texel of voxel (0,0,0) in the `density_atlas` 3D image; w: first brick in `density_occupancy`
};

SL_NAMESPACE_END
#endif
