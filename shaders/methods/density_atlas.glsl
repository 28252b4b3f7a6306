// density_atlas: one grid of the resolved density (buffer `density`) into its place in the
// 3D image `density_atlas` (at the grid's atlas_origin), one texel per invocation. A storage
// write replaces vkCmdCopyBufferToImage, which took 0.31 ms for hero's 8 MiB grid on an H100
// (results/perf/h100-2026-12-23b/targets/). Included by density_atlas.comp.glsl (R32_SFLOAT)
// and density_atlas_half.comp.glsl (R16_SFLOAT), which define DENSITY_ATLAS_FORMAT and
// DENSITY_ATLAS_MAX (the largest finite value of the format: the half image clamps, not inf).
// The image holds density x voxel size (crossings per voxel length, dimensionless), which
// does not grow as a scene shrinks: a micrometre-scale groom's density per metre is far
// beyond 16-bit floats (HardCases scene_scale_micrometre); methods/density_sample.glsl
// divides the voxel size out once per grid. With DENSITY_ATLAS_MOMENTS the image has a second
// channel, that value squared: its mip levels then hold the mean square over each texel's
// footprint, and with the first the density's variance across a cone (a cone_model).
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/density_grid.h"
layout(local_size_x = 8, local_size_y = 8, local_size_z = 4) in;

layout(std430, binding = 0) readonly buffer DensityGrids { DensityGridGpu grids[]; };
layout(std430, binding = 1) readonly buffer Density { float density[]; };
layout(binding = 2, DENSITY_ATLAS_FORMAT) uniform writeonly image3D density_atlas;
layout(push_constant) uniform Push { DensityResolvePush pc; };

void main() {
    DensityGridGpu g = grids[pc.grid];
    uvec3 c = gl_GlobalInvocationID;
    if (any(greaterThanEqual(c, g.dims_offset.xyz))) return;
    float d = density[g.dims_offset.w + c.x + g.dims_offset.x * (c.y + g.dims_offset.y * c.z)];
    float v = min(d * g.origin_voxel.w, DENSITY_ATLAS_MAX);
#ifdef DENSITY_ATLAS_MOMENTS
    imageStore(density_atlas, ivec3(g.atlas_origin.xyz + c), vec4(v, min(v * v, DENSITY_ATLAS_MAX), 0.0, 0.0));
#else
    imageStore(density_atlas, ivec3(g.atlas_origin.xyz + c), vec4(v));
#endif
}
