#version 460
// volume_raymarch, the environment's far field (methods/environment_far.glsl): for every cell
// of one grid, T from the cell's centre to the end of every grid towards each of the
// environment's directions (the first ENV_DIRECTIONS environment lights), marched as the vertex
// pass marches them without a far field (ENVIRONMENT_STEPS growing by ENVIRONMENT_STEP_GROWTH,
// from the density image). One cell per invocation; nothing where the grid's groom lists too
// few vertices for the far field to pay (environment_far_active), whose vertices then march.
// T itself is stored and interpolated by default, not -ln T (OPTICAL_DEPTH, a method's
// environment_far_interpolation): the mean of exp(-tau) over a cell's neighbours is above exp
// of their mean tau (Jensen), and interpolating tau darkened dense hair (results/training/README.md,
// "far field").
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#define DENSITY_ATLAS 1
#include "methods/density_grid.h"
// 256 lanes a group: where the far field is not marched every group returns at once, and fewer
// groups return sooner (the crowd's 12 grids: 0.042 ms of empty groups of 64 on an H200).
layout(local_size_x = 8, local_size_y = 8, local_size_z = 4) in;
layout(constant_id = 0) const uint ENVIRONMENT_STEPS = 16;
layout(constant_id = 1) const float ENVIRONMENT_STEP_GROWTH = 1.0;
layout(constant_id = 2) const bool EARLY_STOP = true;
layout(constant_id = 3) const uint CELL = 2;  // voxels per cell side
layout(constant_id = 4) const float VERTICES_PER_CELL = 0.5;  // environment_far_active's
layout(constant_id = 5) const bool OPTICAL_DEPTH = false;  // store -ln T (environment_far_value)

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer DensityGrids { DensityGridGpu grids[]; };
#define DENSITY_BINDING 3
#define DENSITY_TRANSMITTANCE
#include "methods/density_sample.glsl"
layout(std430, binding = 4) readonly buffer EnvironmentFarGrids { EnvironmentFarGridGpu environment_far_grids[]; };
layout(binding = 5, rgba16f) uniform writeonly image3D environment_far;
layout(std430, binding = 6) readonly buffer VertexListArgs { uvec4 vertex_list_args[]; };
#include "methods/environment_far.glsl"
layout(push_constant) uniform Push { DensityResolvePush pc; };  // grid = model: one grid per groom

void main() {
    DensityGridGpu g = grids[pc.grid];
    EnvironmentFarGridGpu f = environment_far_grids[pc.grid];
    uvec3 c = gl_GlobalInvocationID;
    if (any(greaterThanEqual(c, f.cells_z.xyz)) || !environment_far_active(f, pc.grid, VERTICES_PER_CELL)) return;
    vec3 p = g.origin_voxel.xyz + (vec3(c) + 0.5) * (g.origin_voxel.w * float(CELL));
    vec4 T[ENV_DIRECTIONS / 4u];
    for (uint h = 0u; h < ENV_DIRECTIONS / 4u; ++h) T[h] = vec4(environment_far_value(OPTICAL_DEPTH, 1.0));
    uint slot = 0u;
    for (uint l = 0u; l < frame.lights.x && slot < ENV_DIRECTIONS; ++l) {
        LightGpu light = frame.light[l];
        if (!is_environment_light(light)) continue;
        T[slot / 4u][slot % 4u] = environment_far_value(OPTICAL_DEPTH, density_transmittance(p, -light.direction_type.xyz, 1e30, ENVIRONMENT_STEPS, 0.5,
                                                        EARLY_STOP, 0.0, ENVIRONMENT_STEP_GROWTH, 0.0, false,
                                                        DENSITY_CONE_MEAN));
        ++slot;
    }
    for (uint h = 0u; h < ENV_DIRECTIONS / 4u; ++h)
        imageStore(environment_far, ivec3(c.xy, environment_far_z(f, h * 4u, float(c.z))), T[h]);
}
