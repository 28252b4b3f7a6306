#version 460
// skin_shadows: hair shadows on the meshes from the hair density volume (the talk: "For
// skin pixels, we use volumetric raymarch shadows ... we can get ambient and specular
// occlusion with the same method"). Per mesh pixel of the visibility buffer:
// - per shadow-casting light: transmittance along the ray to the light, prod t_g^tau_g
//   over the grooms' grids (tau: optical depth = expected fibre crossings), STEPS samples
//   per grid from start_offset voxels off the surface to the grid exit (or the light);
// - ambient occlusion: the mean transmittance over AO_DIRECTIONS cosine-distributed
//   directions about the normal (Malley's method on a Vogel disk, fixed per pixel: no
//   noise), each marched over [start, ao_distance] in AO_STEPS samples;
// - specular occlusion: transmittance along the view ray's reflection, to the grid exit.
// Environment directions (type flag 256) get 1: the AO covers the environment term.
// Lights facing away from the surface get 1 (their term is zero). Background pixels: all 1.
// Output per pixel: (stride + 1) uints, stride = (lights + 3) / 4: 4 x unorm8 per 4 lights
// (as light_visibility), then packUnorm2x16(AO, SO).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "shared/mesh_surface.glsl"
#include "shared/lights.glsl"
#include "methods/density_grid.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const uint STEPS = 32;
layout(constant_id = 1) const uint AO_DIRECTIONS = 8;
layout(constant_id = 2) const uint AO_STEPS = 8;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer MeshPositions { vec4 mesh_positions[]; };
layout(std430, binding = 3) readonly buffer MeshNormals { vec4 mesh_normals[]; };
layout(std430, binding = 4) readonly buffer MeshIndices { uint mesh_indices[]; };
layout(std430, binding = 5) readonly buffer MeshVis { uvec2 mesh_vis[]; };  // lo: triangle, hi: depth bits
layout(std430, binding = 6) readonly buffer DensityGrids { DensityGridGpu grids[]; };
layout(std430, binding = 7) readonly buffer Density { float density[]; };
layout(std430, binding = 8) writeonly buffer SkinShadow { uint skin_shadow[]; };
#define DENSITY_TRANSMITTANCE
#include "methods/density_sample.glsl"
layout(push_constant) uniform Push { SkinShadowsPush pc; };

// Transmittance along p + t w, t in [start_offset voxels, t_max], through every groom's grid.
float transmittance(vec3 p, vec3 w, float t_max, uint steps) {
    float T = density_transmittance(p, w, t_max, steps, 0.5, true, pc.start_offset, 0.0, 0.0, false, DENSITY_CONE_MEAN);
    return T >= 0.0 ? T : 1.0;  // a non-finite surface point stays lit
}

void main() {
    uvec2 pix = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(pix, frame.screen.xy))) return;
    uint i = pix.y * frame.screen.x + pix.x;
    uint stride = (frame.lights.x + 3u) / 4u, base = i * (stride + 1u);
    uvec2 vis = mesh_vis[i];
    if (vis.y == 0xFFFFFFFFu) {
        for (uint w = 0u; w < stride; ++w) skin_shadow[base + w] = 0xFFFFFFFFu;
        skin_shadow[base + stride] = 0xFFFFFFFFu;
        return;
    }
    // The surface point and normal exactly as mesh_shade reconstructs them (shared/mesh_surface.glsl).
    uint t = vis.x;
    MeshSurface surf = mesh_surface(frame.inv_view_proj, frame.eye_focal.xyz, frame.screen.xy, pix,
                                    mesh_positions[mesh_indices[3 * t]].xyz, mesh_positions[mesh_indices[3 * t + 1]].xyz,
                                    mesh_positions[mesh_indices[3 * t + 2]].xyz, mesh_normals[mesh_indices[3 * t]].xyz,
                                    mesh_normals[mesh_indices[3 * t + 1]].xyz, mesh_normals[mesh_indices[3 * t + 2]].xyz);
    vec3 pos = surf.pos, n = surf.normal, dir = surf.dir;

    for (uint l0 = 0u; l0 < frame.lights.x; l0 += 4u) {
        vec4 f = vec4(1.0);
        for (uint j = 0u; j < 4u && l0 + j < frame.lights.x; ++j) {
            LightSample ls = sample_light(frame.light[l0 + j], pos);
            if (ls.shadows && !ls.is_environment && dot(n, ls.wi) > 0.0) f[j] = transmittance(pos, ls.wi, ls.distance, STEPS);
        }
        skin_shadow[base + l0 / 4u] = packUnorm4x8(clamp(f, 0.0, 1.0));
    }

    // Tangent frame from the world up axis: continuous except at n = +-up.
    vec3 tx = cross(vec3(0.0, 1.0, 0.0), n);
    tx = dot(tx, tx) > 1e-6 ? normalize(tx) : vec3(1.0, 0.0, 0.0);
    vec3 ty = cross(n, tx);
    float ao = 0.0;
    for (uint k = 0u; k < AO_DIRECTIONS; ++k) {
        // Uniform on the unit disk (Vogel spiral), lifted to the hemisphere: cosine-distributed.
        float r = sqrt((float(k) + 0.5) / float(AO_DIRECTIONS)), phi = 2.39996323 * float(k);
        vec3 w = normalize(r * cos(phi) * tx + r * sin(phi) * ty + sqrt(max(1.0 - r * r, 0.0)) * n);
        ao += transmittance(pos, w, pc.ao_distance, AO_STEPS);
    }
    ao = AO_DIRECTIONS > 0u ? ao / float(AO_DIRECTIONS) : 1.0;
    float so = transmittance(pos, reflect(dir, n), 1e30, STEPS);
    skin_shadow[base + stride] = packUnorm2x16(clamp(vec2(ao, so), 0.0, 1.0));
}
