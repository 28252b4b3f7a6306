// Structs shared by the effect passes (pipeline/stages/{simulate,skin,motion}.cpp) and their
// shaders (shaders/stages/{simulate,skin,motion}*.comp.glsl).
#ifndef STRANDLAB_EFFECT_TYPES_H
#define STRANDLAB_EFFECT_TYPES_H
#include "shared/prelude.h"

SL_NAMESPACE_BEGIN

// Per-frame parameters of the hair simulation (buffer `sim_params`), all in head space
// (the head mesh's rest pose in world coordinates).
struct SimParamsGpu {
    mat4 frame_change;      // head space of the previous frame -> this frame's (inertia of the head joint)
    vec4 gravity_dt;        // xyz: gravity in head space; w: substep length (s)
    vec4 wind;              // xyz: wind acceleration in head space; w: turbulence
    vec4 wind_time;         // x: gust spatial frequency (1/m), y: time (s), z: s_damping, w: air drag (1/s)
    vec4 sdf_origin_voxel;  // xyz: SDF origin (corner); w: voxel size
    uvec4 sdf_dims;         // xyz: SDF voxels per axis; w: 1 if collisions are on
    vec4 collision;         // x: margin (m); y: a pushed-out vertex this far out is done (m); z: Newton steps at most
    uvec4 counts;           // x: strands, y: vertices, z: substeps, w: 1 = a new frame: commit the last result first
    uvec4 flags;            // x: 1 = write `positions` (no skinning); y: 1 = apply frame_change (not the identity);
                            // z: 1 = skip collisions the SDF's Lipschitz bound rules out (collision_skip)
};

SL_NAMESPACE_END
#endif
