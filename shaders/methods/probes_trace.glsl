// probes_trace (shared by probes_trace.comp.glsl, which reads the density buffer, and
// probes_trace_atlas.comp.glsl, which samples the `density_atlas` 3D image with the texture
// unit's trilinear filter): per visibility probe (a hair vertex every `spacing` along its strand),
// RAYS stochastic directions (a spherical Fibonacci set turned by a per-probe random
// rotation, methods/probes_basis.h) march the density volume; the visibility of a ray is
// the transmittance prod_g t_g^tau_g over every groom's grid it crosses (tau: expected fibre
// crossings, STEPS samples per grid from start_offset voxels off the probe to the grid
// exit, one per-ray jitter). The visibility function is projected into the basis and
// written as COEFFS floats per probe to `probe_coeffs`. With LISTED, only the probes that
// listed vertices look up (probe_list; methods/probes.h, `listed`), in an indirect dispatch.
// LANES adjacent lanes of a subgroup share a probe, each tracing every LANES-th ray, and sum
// their projections' sums by shuffles: one lane a probe left a fraction of the GPU busy
// (training-long: 95,000 probes) and its rays' fetches in series.
// The talk: "a fixed amount of ray traces stochastically to get a spherical visibility
// function for each shading point and
// encode it into spherical harmonic or spherical gaussian".
#ifndef STRANDLAB_PROBES_TRACE_GLSL
#define STRANDLAB_PROBES_TRACE_GLSL
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/density_grid.h"
#include "methods/probes_basis.h"
#extension GL_KHR_shader_subgroup_shuffle : require
layout(local_size_x = PROBES_TRACE_GROUP) in;
layout(constant_id = 0) const uint RAYS = 32;
layout(constant_id = 1) const uint STEPS = 24;
layout(constant_id = 2) const uint BASIS = 0;
layout(constant_id = 3) const uint LISTED = 0;  // 1: the probes of probe_list (probes_list.comp.glsl)
layout(constant_id = 4) const uint LANES = 8;  // lanes a probe: a power of two dividing the subgroup
layout(constant_id = 5) const float STEP_GROWTH = 0.0;  // steps growing away from the probe (density_sample.glsl)
layout(constant_id = 6) const float CONE = 0.0;  // a ray's cone, width per distance (density_sample.glsl; 0: the ray alone)
layout(constant_id = 7) const bool CONE_BLEND = false;  // blend the two nearest mip levels (else the nearest)
layout(constant_id = 8) const uint CONE_MODEL = DENSITY_CONE_MEAN;  // the cone's transmittance (methods/density_grid.h)

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 3) readonly buffer DensityGrids { DensityGridGpu grids[]; };
#define DENSITY_BINDING 4  // the density buffer, or its 3D image (methods/density_sample.glsl)
#define DENSITY_TRANSMITTANCE
#include "methods/density_sample.glsl"
layout(std430, binding = 5) readonly buffer ProbeVertex { uint probe_vertex[]; };
layout(std430, binding = 6) readonly buffer ProbesGramInverse { float gram_inverse[]; };  // 9x9, row-major (sg)
layout(std430, binding = 7) writeonly buffer ProbeCoeffs { float probe_coeffs[]; };
layout(std430, binding = 8) readonly buffer ProbeList { uint probe_list[]; };
layout(std430, binding = 9) readonly buffer ProbeListArgs { uvec4 probe_list_args; };
layout(push_constant) uniform Push { ProbesTracePush pc; };

void main() {
    // A probe's lanes are LANES adjacent invocations of one subgroup, so they return together.
    // The listed dispatch comes in rows of groups (probes_list.comp.glsl); the other has one row.
    uint id = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * PROBES_TRACE_GROUP + gl_LocalInvocationID.x;
    uint i = id / LANES, lane = id % LANES;
    uint probe;
    if (LISTED == 1u) {
        if (i >= probe_list_args.w) return;
        probe = probe_list[i];
    } else {
        if (i >= pc.probe_count) return;
        probe = pc.first_probe + i;
    }
    vec3 p = positions[probe_vertex[probe]].xyz;
    vec4 q = probes_rotation(probe, pc.seed);
    float S[9], Q[9], b[9];
    for (uint k = 0u; k < PROBES_MAX_COEFFS; ++k) { S[k] = 0.0; Q[k] = 0.0; }
    float M = 0.0;
    for (uint j = lane; j < RAYS; j += LANES) {
        vec3 wi = probes_ray_direction(q, j, RAYS);
        float jitter = probes_unit(probes_hash(probe * RAYS + j + pc.seed * 0x632BE5ABu));
        float V = density_transmittance(p, wi, 1e30, STEPS, jitter, true, pc.start_offset, STEP_GROWTH, CONE, CONE_BLEND, CONE_MODEL);
        if (!(V >= 0.0)) V = 1.0;  // a non-finite vertex: keep it lit rather than spread NaN
        probes_basis_eval(BASIS, pc.sharpness, wi, b);
        for (uint k = 0u; k < PROBES_MAX_COEFFS; ++k) { S[k] += b[k] * V; Q[k] += b[k]; }
        M += V;
    }
    for (uint o = 1u; o < LANES; o <<= 1u) {  // butterfly: every lane of the probe gets the sums
        for (uint k = 0u; k < PROBES_MAX_COEFFS; ++k) {
            S[k] += subgroupShuffleXor(S[k], o);
            Q[k] += subgroupShuffleXor(Q[k], o);
        }
        M += subgroupShuffleXor(M, o);
    }
    if (lane != 0u) return;
    probes_projection(BASIS, pc.sharpness, S, Q, M, RAYS, b);
    uint n = probes_coeff_count(BASIS);
    for (uint r = 0u; r < n; ++r) {
        float c = b[r];
        if (BASIS == PROBES_SG) {
            c = 0.0;
            for (uint k = 0u; k < n; ++k) c += gram_inverse[r * 9u + k] * b[k];
        }
        probe_coeffs[probe * n + r] = c;
    }
}
#endif
