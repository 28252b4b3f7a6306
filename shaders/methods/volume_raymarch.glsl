// volume_raymarch: per vertex and shadow-casting light, march the density volume towards
// the light (the talk: "estimate global scattering at runtime by raymarching the hair
// density volume"). Every groom's grid the ray crosses contributes its optical depth tau
// (expected fibre crossings) with its own fibre transmittance: T = prod t_g^tau_g.
// Each grid is marched in STEPS steps from start_offset voxels off the vertex to where the
// ray leaves the grid (or reaches a point or spot light); samples at step midpoints, equal
// steps with STEP_GROWTH 0, growing away from the vertex above it (no jitter;
// ENVIRONMENT_STEPS and ENVIRONMENT_STEP_GROWTH towards the environment's directions); with
// EARLY_STOP a march stops once its result rounds to 0 in 8 bits. With SHARE_DIRECTIONS a
// light whose rays are another's (directional lights of one direction, point and spot lights
// at one position, marched alike) takes that light's result unmarched.
// Output: light_visibility, 4 x unorm8 per uint.
// With ENVIRONMENT_NEAR the environment's directions read most of their ray from a far field
// marched once per coarse cell (environment_near_far below).
// Included by volume_raymarch_lights.comp.glsl (density from the buffer),
// volume_raymarch_atlas.comp.glsl (DENSITY_ATLAS: from the 3D image, hardware trilinear) and
// volume_raymarch_atlas_far.comp.glsl (that and ENVIRONMENT_FAR: the far field's image too).
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "shared/lights.glsl"
#include "methods/density_grid.h"
#define VERTEX_LIST_BINDING 6
#include "shared/vertex_list.glsl"
layout(local_size_x = VERTEX_LIST_GROUP) in;  // over the vertex list
layout(constant_id = 0) const uint STEPS = 32;
layout(constant_id = 1) const bool EARLY_STOP = true;
layout(constant_id = 2) const bool SHARE_DIRECTIONS = true;
layout(constant_id = 3) const uint ENVIRONMENT_STEPS = 32;  // towards the environment's directions
layout(constant_id = 4) const float STEP_GROWTH = 0.0;  // steps growing away from the vertex (density_sample.glsl)
layout(constant_id = 5) const float ENVIRONMENT_STEP_GROWTH = 0.0;  // towards the environment's directions
// An environment direction's cone, width per distance (density_sample.glsl; 0: its axis alone).
layout(constant_id = 6) const float ENVIRONMENT_CONE = 0.0;
layout(constant_id = 7) const bool CONE_BLEND = false;  // blend the two nearest mip levels (else the nearest)
layout(constant_id = 8) const uint CONE_MODEL = DENSITY_CONE_MEAN;  // the cone's transmittance (methods/density_grid.h)
// With ENVIRONMENT_NEAR > 0 (voxels of the vertex's grid) an environment direction marches
// that far in ENVIRONMENT_NEAR_STEPS even steps and reads the rest from the far field's cells
// of ENVIRONMENT_FAR_CELL voxels (methods/environment_far.glsl; volume_raymarch_atlas_far only).
layout(constant_id = 9) const float ENVIRONMENT_NEAR = 0.0;
layout(constant_id = 10) const uint ENVIRONMENT_NEAR_STEPS = 4;
layout(constant_id = 11) const uint ENVIRONMENT_FAR_CELL = 2;
layout(constant_id = 12) const float ENVIRONMENT_FAR_VERTICES = 0.5;  // environment_far_active's per_cell
layout(constant_id = 13) const bool ENVIRONMENT_FAR_DEPTH = false;    // the far field holds -ln T

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 3) readonly buffer DensityGrids { DensityGridGpu grids[]; };
#define DENSITY_BINDING 4  // the density buffer, or its 3D image (methods/density_sample.glsl)
#define DENSITY_TRANSMITTANCE
#include "methods/density_sample.glsl"
// Read back too: a light sharing an earlier group's direction copies that light's byte.
layout(std430, binding = 5) buffer LightVisibility { uint light_visibility[]; };
layout(push_constant) uniform Push { RaymarchPush pc; };
#ifdef ENVIRONMENT_FAR
#define ENVIRONMENT_FAR_SAMPLER
#define ENVIRONMENT_FAR_BINDING 8  // after the vertex list's two
#endif
#include "methods/environment_far.glsl"

// The first light k <= j whose shadow rays from any point are light j's: both cast shadows,
// both are directional with one direction, or both positional at one position, and both are
// marched alike (an environment direction takes ENVIRONMENT_STEPS, its growth, its cone and its far field). The same for
// every vertex (lights are per frame): main computes it once per workgroup.
uint shared_with(uint j) {
    LightGpu a = frame.light[j];
    bool dir_a = (uint(a.direction_type.w) & LIGHT_TYPE_MASK) == LIGHT_DIRECTIONAL;
    bool env_a = is_environment_light(a);
    for (uint k = 0u; k < j; ++k) {
        LightGpu b = frame.light[k];
        bool dir_b = (uint(b.direction_type.w) & LIGHT_TYPE_MASK) == LIGHT_DIRECTIONAL;
        bool env_b = is_environment_light(b);
        bool alike = ENVIRONMENT_STEPS == STEPS && ENVIRONMENT_STEP_GROWTH == STEP_GROWTH && ENVIRONMENT_CONE == 0.0 &&
                     ENVIRONMENT_NEAR == 0.0;
        if (b.radiance_shadows.w > 0.5 && dir_a == dir_b && (alike || env_a == env_b) &&
            (dir_a ? a.direction_type.xyz == b.direction_type.xyz : a.position_cos.xyz == b.position_cos.xyz))
            return k;
    }
    return j;
}

shared uint share_source[MAX_LIGHTS];  // shared_with(l) of every light l
shared uint env_slot[MAX_LIGHTS];      // environment_slot(l) of every light l, with a far field

// An environment direction's T from p with the far field: the near march times T_far at its
// end (methods/environment_far.glsl), or where that end leaves the vertex's grid the march on
// from there (only other grooms' grids can lie beyond).
#ifdef ENVIRONMENT_FAR
float environment_near_far(ModelGpu m, vec3 p, vec3 w, uint slot) {
    uint grid = m.vertices.w;
    DensityGridGpu g = grids[grid];
    EnvironmentFarGridGpu f = environment_far_grids[grid];
    float near = ENVIRONMENT_NEAR * g.origin_voxel.w;
    float T = density_transmittance(p, w, near, ENVIRONMENT_NEAR_STEPS, 0.5, EARLY_STOP, pc.start_offset, 0.0, 0.0,
                                    false, DENSITY_CONE_MEAN);
    if (EARLY_STOP && T == 0.0) return 0.0;
    vec3 q = p + w * near;
    float T_far;
    if (!environment_far_transmittance(g, f, q, slot, float(ENVIRONMENT_FAR_CELL), ENVIRONMENT_FAR_DEPTH, T_far))
        T_far = density_transmittance(q, w, 1e30, ENVIRONMENT_STEPS, 0.5, EARLY_STOP, 0.0, ENVIRONMENT_STEP_GROWTH,
                                      0.0, false, DENSITY_CONE_MEAN);
    return T * T_far;
}
bool environment_far_active(uint grid) {
    return environment_far_active(environment_far_grids[grid], grid, ENVIRONMENT_FAR_VERTICES);
}
#else
float environment_near_far(ModelGpu m, vec3 p, vec3 w, uint slot) { return 1.0; }  // never called
bool environment_far_active(uint grid) { return false; }
#endif

void main() {
    uint l = gl_LocalInvocationID.x;
    if (SHARE_DIRECTIONS && l < min(frame.lights.x, MAX_LIGHTS)) share_source[l] = shared_with(l);
    if (ENVIRONMENT_NEAR > 0.0 && l < min(frame.lights.x, MAX_LIGHTS)) env_slot[l] = environment_slot(l);
    if (SHARE_DIRECTIONS || ENVIRONMENT_NEAR > 0.0) barrier();  // before any lane returns: the barrier needs them all
    ModelGpu m = models[pc.model];
    uint i;
    if (!listed_vertex(pc.model, m.render.x, i)) return;
    uint v = m.vertices.x + i;
    vec3 p = positions[v].xyz;
    uint stride = m.vertices.z;
    // Whether this groom's far field was marched this frame (else its vertices march whole rays).
    bool far_active = ENVIRONMENT_NEAR > 0.0 && environment_far_active(m.vertices.w);
    for (uint l0 = 0u; l0 < frame.lights.x; l0 += 4u) {
        vec4 vis = vec4(1.0);
        for (uint j = 0u; j < 4u && l0 + j < frame.lights.x; ++j) {
            LightSample ls = sample_light(frame.light[l0 + j], p);
            if (!ls.shadows) continue;
            uint k = SHARE_DIRECTIONS ? share_source[l0 + j] : l0 + j;
            if (k == l0 + j) {
                bool env = ls.is_environment;
                if (env && far_active) vis[j] = environment_near_far(m, p, ls.wi, env_slot[l0 + j]);
                else vis[j] = density_transmittance(p, ls.wi, ls.distance, env ? ENVIRONMENT_STEPS : STEPS, 0.5, EARLY_STOP,
                                               pc.start_offset, env ? ENVIRONMENT_STEP_GROWTH : STEP_GROWTH,
                                               env ? ENVIRONMENT_CONE : 0.0, CONE_BLEND, CONE_MODEL);
                // A non-finite vertex gives NaN, which would pack to an undefined byte: keep it lit.
                if (!(vis[j] >= 0.0)) vis[j] = 1.0;
            } else if (k >= l0) {
                vis[j] = vis[k - l0];
            } else {  // an earlier group's byte, already written by this invocation
                vis[j] = unpackUnorm4x8(light_visibility[v * stride + k / 4u])[k % 4u];
            }
        }
        light_visibility[v * stride + l0 / 4u] = packUnorm4x8(clamp(vis, 0.0, 1.0));
    }
}
