// The density volume shared by C++ (methods/density_volume.h) and GLSL: one grid per
// groom, concatenated in the buffer `density` (one float per voxel after the `density`
// pass), described by `density_grids` (one DensityGridGpu per groom, in groom order).
// Voxel (i, j, k) of grid g is density[offset + i + nx * (j + ny * k)]; its centre is at
// origin + (ijk + 0.5) * voxel. The value is fibre projected area per unit volume (1 /
// scene unit), so integrating it along a ray gives the expected number of fibre crossings.
// volume-raymarch may also copy the grids into one 3D image, `density_atlas`, for the
// texture unit's trilinear filter: stacked along z with a slice of zeros between grids
// (so filtering never blends two grids), narrower grids padded with zeros.
#ifndef STRANDLAB_DENSITY_GRID_H
#define STRANDLAB_DENSITY_GRID_H
#include "shared/prelude.h"

SL_NAMESPACE_BEGIN

SL_CONST uint DENSITY_MAX_RESOLUTION = 256;  // voxels along the longest axis (256^3 floats = 64 MiB)
// The splat accumulates crossings per voxel length (2 r l / voxel^2, dimensionless) as
// 32-bit fixed point with this scale: 3.8e-6 resolution, wraps above 16384 per voxel
// (fibres filling a voxel give about 1.3 voxel / r, i.e. a few hundred at most).
SL_CONST float DENSITY_FIXED_SCALE = 262144.0;

// How a cone's sample turns the density across the cone into transmittance
// (methods/density_sample.glsl, a method's cone_model): from the mean alone (exp of the mean
// optical depth, darker than the cone's mean transmittance wherever the density varies in
// it), or from the mean and variance that the atlas's second channel (density squared, with
// the same mip levels) gives, as a gamma distribution or as a two-point one (no fibres or
// m + v / m of them).
SL_CONST uint DENSITY_CONE_MEAN = 0;
SL_CONST uint DENSITY_CONE_GAMMA = 1;
SL_CONST uint DENSITY_CONE_TWO_POINT = 2;

struct DensityGridGpu {
    vec4 origin_voxel;   // xyz: world position of the corner of voxel (0,0,0); w: voxel size
    uvec4 dims_offset;   // xyz: voxels per axis; w: first voxel of the grid in `density`
    uvec4 atlas_origin;  // xyz: texel of voxel (0,0,0) in the `density_atlas` 3D image; w: unused
};

// volume-raymarch's far field of the environment (methods/environment_far.glsl): per grid,
// T towards each of the ENV_DIRECTIONS directions from the centre of every cell (a cube of
// `environment_far_cell` voxels), four directions a texel in the RGBA 3D image
// `environment_far`: the grid's first four directions in cells_z.z slices from texel z
// cells_z.w, then a slice of zeros, then the other four.
struct EnvironmentFarGridGpu {
    uvec4 cells_z;  // xyz: cells per axis; w: texel z of the grid's first slice
};

SL_NAMESPACE_END
#endif
