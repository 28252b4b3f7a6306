#version 460
// compose: each hair model over the meshes, back to front (models are ordered far to near
// by the CPU), from its space in the visibility atlas; downscaled models are sampled
// stochastically (Poisson disk, shared/compose_math.h).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/raster_math.h"
#include "shared/atlas.glsl"
#include "shared/compose_math.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const uint ALPHA_DEGREE = 2;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer Clip { ClipVertex clip[]; };
layout(std430, binding = 3) readonly buffer Shaded { vec4 shaded[]; };
layout(std430, binding = 4) readonly buffer Atlas { uint atlas[]; };
layout(std430, binding = 5) readonly buffer MeshColor { vec4 mesh_color[]; };
layout(std430, binding = 6) writeonly buffer Out { vec4 out_color[]; };
layout(std430, binding = 7) readonly buffer Flags { uint vertex_flags[]; };
layout(push_constant) uniform Push { uint atlas_pixels; } pc;

void main() {
    uvec2 pix = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(pix, frame.screen.xy))) return;
    uint idx = pix.y * frame.screen.x + pix.x;
    vec3 color = mesh_color[idx].xyz;
    for (uint mi = 0; mi < frame.screen.w; ++mi) {
        ModelGpu m = models[mi];
        if (m.atlas.z == 0u) continue;
        uint shift = m.atlas.y;
        uvec2 t = (pix >> shift) / ATLAS_TILE;
        if (any(lessThan(t, m.tile_rect.xy)) || any(greaterThanEqual(t, m.tile_rect.xy + m.tile_rect.zw))) continue;
        uvec2 rect_hi = min((m.tile_rect.xy + m.tile_rect.zw) * ATLAS_TILE - 1u, (frame.screen.xy - 1u) >> shift);
        uvec2 mp = overflow_sample(pix, shift, m.tile_rect.xy * ATLAS_TILE, rect_hi);
        uint p = atlas_pixel(m, mp);
        uint additive = atlas[3u * pc.atlas_pixels + p];
        if (additive == 0u && atlas[p] == PAYLOAD_EMPTY) continue;
        vec4 cov = vec4(0.0);
        vec3 rad[3] = {vec3(0.0), vec3(0.0), vec3(0.0)};
        uint n = 0u;
        for (uint k = 0u; k < ATLAS_LAYERS; ++k) {
            uint payload = atlas[k * pc.atlas_pixels + p];
            if (payload == PAYLOAD_EMPTY) break;
            uint v = m.vertices.x + (payload & SEGMENT_MASK), stride = max(m.draw.x, 1u), f0 = vertex_flags[v];
            uint span = max(segment_span(stride, f0, (stride > 1u && (f0 & VERTEX_HAS_NEXT) != 0u) ? vertex_flags[v + 1u] : 0u), 1u);
            ivec4 c0 = clip[v].data, c1 = clip[v + span].data;
            ivec2 a = c0.xy >> shift, b = c1.xy >> shift;
            int r = segment_half_width(c0.w, c1.w, shift);
            int64_t len = isqrt64(int64_t(b.x - a.x) * int64_t(b.x - a.x) + int64_t(b.y - a.y) * int64_t(b.y - a.y));
            PixelSample s = segment_pixel(a, b, uint(c0.z) & 0xFFFFu, uint(c1.z) & 0xFFFFu, r, len, int(mp.x), int(mp.y));
            cov[n] = s.coverage;
            rad[n] = mix(shaded[v].xyz, shaded[v + span].xyz, s.t);
            ++n;
        }
        vec4 hair = compose_pixel(n, cov, rad[0], rad[1], rad[2], float(additive) / float(COVERAGE_SCALE), ALPHA_DEGREE);
        color = hair.xyz + (1.0 - hair.w) * color;
    }
    out_color[idx] = vec4(color, 1.0);
}
