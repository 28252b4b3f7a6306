#version 460
// mesh_shade: resolves the mesh visibility buffer into radiance (Lambert) and the
// full-resolution linear depth the hair rasterizer tests against. Background pixels show
// the environment radiance (as rays escaping the path-traced reference do).
// SKIN_SHADOWS (the skin-shadows effect, pipeline/effects/skin_shadows.h): the hair's
// shadow factor per pixel and shadow-casting light and its ambient occlusion (on the
// environment term of shadow-casting environments) from `skin_shadow`. Off, this is the
// original shading exactly.
// SHADOW_MAPS (the shadow-maps effect, pipeline/effects/shadow_maps.h): each shadow-casting
// light with a shadow map is scaled by its PCF lookup (meshes, and the hair's proxies on
// receivers that take them). Off, likewise the original shading exactly.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/mesh_surface.glsl"
#include "shared/lights.glsl"
#include "shared/shadow_map.h"
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer MeshPositions { vec4 mesh_positions[]; };
layout(std430, binding = 2) readonly buffer MeshNormals { vec4 mesh_normals[]; };  // xyz normal, w unused
layout(std430, binding = 3) readonly buffer MeshAlbedo { vec4 mesh_albedo[]; };    // per triangle
layout(std430, binding = 4) readonly buffer MeshIndices { uint mesh_indices[]; };
layout(std430, binding = 5) readonly buffer MeshVis { uvec2 mesh_vis[]; };         // lo: triangle, hi: depth bits
layout(std430, binding = 6) writeonly buffer MeshColor { vec4 mesh_color[]; };
layout(std430, binding = 7) writeonly buffer MeshDepth { float mesh_depth[]; };
// Per pixel (stride + 1) uints, stride = (lights + 3) / 4: the lights' factors as 4 x unorm8,
// then packUnorm2x16(ambient occlusion, specular occlusion).
layout(std430, binding = 8) readonly buffer SkinShadow { uint skin_shadow[]; };
layout(constant_id = 0) const bool SKIN_SHADOWS = false;
layout(std430, binding = 9) readonly buffer ShadowFrame { ShadowFrameGpu shadow_frame[]; };
layout(std430, binding = 10) readonly buffer ShadowDepth { uint shadow_depth[]; };
layout(std430, binding = 11) readonly buffer ShadowReceiver { uint shadow_receiver[]; };  // per triangle
layout(constant_id = 1) const bool SHADOW_MAPS = false;
#include "shared/shadow_lookup.glsl"

void main() {
    uvec2 pix = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(pix, frame.screen.xy))) return;
    uint i = pix.y * frame.screen.x + pix.x;
    uvec2 vis = mesh_vis[i];
    if (vis.y == 0xFFFFFFFFu) {
        mesh_color[i] = vec4(frame.environment.xyz, 0.0);
        mesh_depth[i] = 3.0e38;
        return;
    }
    uint t = vis.x;
    MeshSurface surf = mesh_surface(frame.inv_view_proj, frame.eye_focal.xyz, frame.screen.xy, pix,
                                    mesh_positions[mesh_indices[3 * t]].xyz, mesh_positions[mesh_indices[3 * t + 1]].xyz,
                                    mesh_positions[mesh_indices[3 * t + 2]].xyz, mesh_normals[mesh_indices[3 * t]].xyz,
                                    mesh_normals[mesh_indices[3 * t + 1]].xyz, mesh_normals[mesh_indices[3 * t + 2]].xyz);
    vec3 pos = surf.pos, n = surf.normal, dir = surf.dir;
    vec3 albedo = mesh_albedo[t].xyz;
    // Uniform environment: the cosine-weighted integral over the hemisphere is pi L.
    vec3 radiance = albedo * frame.environment.xyz;
    uint stride = (frame.lights.x + 3u) / 4u, base = i * (stride + 1u);
    if (SKIN_SHADOWS) {
        // Ambient occlusion scales the share of shadow-casting environments (each of the
        // ENV_DIRECTIONS lights of one carries its radiance * 4 pi / ENV_DIRECTIONS). The
        // surface is Lambertian, without a view-dependent term: specular occlusion is not applied.
        float ao = unpackUnorm2x16(skin_shadow[base + stride]).x;
        vec3 env_shadowed = vec3(0.0);
        for (uint l = 0; l < frame.lights.x; ++l) {
            uint type = uint(frame.light[l].direction_type.w);
            if ((type & LIGHT_ENV_FLAG) != 0u && frame.light[l].radiance_shadows.w > 0.5)
                env_shadowed += frame.light[l].radiance_shadows.xyz / (4.0 * PI);
        }
        radiance = albedo * max(frame.environment.xyz - (1.0 - ao) * env_shadowed, vec3(0.0));
    }
    for (uint l = 0; l < frame.lights.x; ++l) {
        LightSample ls = sample_light(frame.light[l], pos);
        if (ls.is_environment) continue;  // already integrated analytically above
        vec3 term = albedo / PI * ls.irradiance * max(dot(n, ls.wi), 0.0);
        if (SKIN_SHADOWS && ls.shadows) term *= unpackUnorm4x8(skin_shadow[base + l / 4u])[l % 4u];
        if (SHADOW_MAPS && ls.shadows) {
            uint map = shadow_frame[0].light_map[l / 4u][l % 4u];
            float c = dot(n, ls.wi);
            if (map > 0u && c > 0.0)
                term *= shadow_factor(shadow_frame[0].map[map - 1u], map - 1u, pos, n, c,
                                      (shadow_receiver[t] & SHADOW_RECEIVES_HAIR) != 0u);
        }
        radiance += term;
    }
    mesh_color[i] = vec4(radiance, 1.0);
    mesh_depth[i] = uintBitsToFloat(vis.y);
}
