// volume-raymarch's far field of the uniform environment (methods/density_grid.h,
// EnvironmentFarGridGpu): T towards one of the environment's directions w from a vertex p is
// T_near x T_far, T_near marched from p over the first `near` of the ray (every grid it
// crosses), T_far the transmittance from q = p + near w to the end of every grid, marched from
// the centres of coarse cells by volume_raymarch_environment_far and interpolated at q by the
// texture unit (T itself, or its optical depth: environment_far_value). The split is exact; what
// is approximate is T_far between cell centres, read beyond the dense hair right around the
// vertex, which the near march samples finely. Include
// after `frame` (the lights) and `vertex_list_args` are declared; define
// ENVIRONMENT_FAR_SAMPLER to have the image and its table declared at bindings
// ENVIRONMENT_FAR_BINDING and + 1.
#ifndef STRANDLAB_ENVIRONMENT_FAR_GLSL
#define STRANDLAB_ENVIRONMENT_FAR_GLSL
#include "methods/density_grid.h"
#include "shared/lights.glsl"

// Which of the environment's ENV_DIRECTIONS directions light j is: the environment lights are
// expanded in place in direction order (pipeline/core/frame_lights.cpp), so the count of those
// before j, modulo ENV_DIRECTIONS (a second environment repeats the first's directions).
uint environment_slot(uint j) {
    uint n = 0u;
    for (uint k = 0u; k < j; ++k) n += is_environment_light(frame.light[k]) ? 1u : 0u;
    return n % ENV_DIRECTIONS;
}

// Whether grid `grid`'s far field is marched this frame: where its groom lists more than
// `per_cell` vertices per cell of the grid (a method's environment_far_vertices; on an H200 a
// cell's march cost 0.44 of what the far field spares a vertex on training-long), so that a
// sparse groom (a crowd's distant character under LOD) does not pay for cells few vertices read.
// The far pass and the vertex pass decide alike, from the same count. Needs `vertex_list_args`
// (shared/vertex_list.glsl).
bool environment_far_active(EnvironmentFarGridGpu f, uint grid, float per_cell) {
    return float(vertex_list_args[grid].w) > per_cell * float(f.cells_z.x * f.cells_z.y * f.cells_z.z);
}

// What the far field stores for a transmittance T: T itself, or with optical_depth -ln T
// (clamped to ENVIRONMENT_FAR_MAX_DEPTH: an early stop's 0 is T = 1e-7, far below a byte's
// 0.5 / 255), which the texture unit then interpolates instead; environment_far_transmittance
// turns it back.
const float ENVIRONMENT_FAR_MAX_DEPTH = 16.0;
float environment_far_value(bool optical_depth, float T) {
    return !optical_depth ? T : T > 0.0 ? min(-log(T), ENVIRONMENT_FAR_MAX_DEPTH) : ENVIRONMENT_FAR_MAX_DEPTH;
}

// The texel z of cell z `cz` (cell units, centres at integer + 0.5) of the slab holding slot's direction.
float environment_far_z(EnvironmentFarGridGpu f, uint slot, float cz) {
    return float(f.cells_z.w + (slot / 4u) * (f.cells_z.z + 1u)) + cz;
}

#ifdef ENVIRONMENT_FAR_SAMPLER
layout(binding = ENVIRONMENT_FAR_BINDING) uniform sampler3D environment_far;
layout(std430, binding = ENVIRONMENT_FAR_BINDING + 1) readonly buffer EnvironmentFarGrids {
    EnvironmentFarGridGpu environment_far_grids[];
};

// T_far at q towards slot's direction, from grid g's cells (`cell` voxels a side); false when q
// lies outside g's box, where the cells hold nothing of the ray.
bool environment_far_transmittance(DensityGridGpu g, EnvironmentFarGridGpu f, vec3 q, uint slot, float cell,
                                   bool optical_depth, out float T) {
    vec3 u = (q - g.origin_voxel.xyz) / (g.origin_voxel.w * cell);  // cell units, centres at integer + 0.5
    T = 1.0;
    if (any(lessThan(u, vec3(0.0))) || any(greaterThan(u * cell, vec3(g.dims_offset.xyz)))) return false;
    // Clamped to the grid's outermost centres: the filter never reaches the neighbouring slab.
    u = clamp(u, vec3(0.5), vec3(f.cells_z.xyz) - 0.5);
    vec3 c = vec3(u.xy, environment_far_z(f, slot, u.z)) / vec3(textureSize(environment_far, 0));
    float v = textureLod(environment_far, c, 0.0)[slot % 4u];  // environment_far_value's
    T = optical_depth ? exp(-v) : v;
    return true;
}
#endif
#endif
