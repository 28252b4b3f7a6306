#version 460
// compose: the transparent pass of the talk ("Composition"). Over the meshes, back to front
// in the CPU's order (pipeline/composition.h): each hair model as a screen quad (its atlas
// rectangle) from its space in the visibility atlas, downscaled models sampled
// stochastically (Poisson disk, shared/compose_math.h); glass panes and particle billboards
// (shared/transparent_math.h), particles soft-blended against the depth so far. Hair writes
// its depth where it is dense enough, so particles drawn after it fade against it.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "shared/raster_math.h"
#include "shared/atlas.glsl"
#include "shared/compose_math.h"
#include "shared/transparent_math.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const uint ALPHA_DEGREE = 2;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer ClipVertices { ClipVertex clip[]; };
layout(std430, binding = 3) readonly buffer Shaded { uint shaded[]; };  // words: see shared/drawn_vertex.h
layout(std430, binding = 4) readonly buffer Atlas { uint atlas[]; };
layout(std430, binding = 5) readonly buffer MeshColor { vec4 mesh_color[]; };
layout(std430, binding = 6) writeonly buffer OutColor { vec4 out_color[]; };
layout(std430, binding = 7) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 8) readonly buffer MeshDepth { float mesh_depth[]; };
layout(std430, binding = 9) readonly buffer ComposeItems { uvec4 items[]; };
layout(std430, binding = 10) readonly buffer Transparents { TransparentGpu quads[]; };
layout(std430, binding = 11) writeonly buffer OutDepth { float out_depth[]; };
layout(std430, binding = 12) readonly buffer ModelAtlas { ModelAtlasGpu model_atlas[]; };
layout(push_constant) uniform Push { ComposePush pc; };

// A drawn vertex's radiance from `shaded` in the frame's format.
vec3 shaded_at(uint slot) {
    if (frame.lights.z == SHADED_RGB9E5) return unpack_rgb9e5(shaded[slot]);
    return uintBitsToFloat(uvec3(shaded[3u * slot], shaded[3u * slot + 1u], shaded[3u * slot + 2u]));
}

void main() {
    uvec2 pix = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(pix, frame.screen.xy))) return;
    uint idx = pix.y * frame.screen.x + pix.x;
    vec3 color = mesh_color[idx].xyz;
    float depth = mesh_depth[idx];
    const vec3 eye = frame.eye_focal.xyz;
    const vec3 dir = screen_ray(frame.inv_view_proj, eye, vec2(pix) + 0.5, vec2(frame.screen.xy));
    const float hair_depth_alpha = uintBitsToFloat(items[0].y);
    for (uint it = 1u; it <= items[0].x; ++it) {
        uvec4 item = items[it];
        if (item.x == COMPOSE_TRANSPARENT) {
            for (uint q = item.y; q < item.y + item.z; ++q) {
                TransparentGpu tq = quads[q];
                if (any(lessThan(ivec2(pix), tq.screen.xy)) || any(greaterThan(ivec2(pix), tq.screen.zw))) continue;
                QuadHit h = quad_hit(tq, eye, dir);
                if (h.t < 0.0) continue;
                float z = -(frame.view * vec4(eye + h.t * dir, 1.0)).z;
                float a = h.alpha * soft_fade(depth, z, tq.axis_u.w);
                color = a * tq.color.xyz + (1.0 - a) * color;
            }
            continue;
        }
        ModelAtlasGpu place = model_atlas[item.y];
        if (place.atlas.z == 0u) continue;
        ModelGpu m = models[item.y];
        uint shift = place.atlas.y;
        uvec4 tr = place.tile_rect;
        uvec2 t = (pix >> shift) / ATLAS_TILE;
        if (any(lessThan(t, tr.xy)) || any(greaterThanEqual(t, tr.xy + tr.zw))) continue;
        uvec2 rect_hi = min((tr.xy + tr.zw) * ATLAS_TILE - 1u, (frame.screen.xy - 1u) >> shift);
        uvec2 mp = overflow_sample(pix, shift, tr.xy * ATLAS_TILE, rect_hi);
        uint p = atlas_pixel(place, mp);
        uint additive = atlas[3u * pc.atlas_pixels + p];
        if (additive == 0u && atlas[p] == PAYLOAD_EMPTY) continue;
        vec4 cov = vec4(0.0);
        vec3 rad[3] = {vec3(0.0), vec3(0.0), vec3(0.0)};
        uint n = 0u, near16 = 0u;
        for (uint k = 0u; k < ATLAS_LAYERS; ++k) {
            uint payload = atlas[k * pc.atlas_pixels + p];
            if (payload == PAYLOAD_EMPTY) break;
            uint v = m.vertices.x + (payload & SEGMENT_MASK), stride = max(m.draw.x, 1u), f0 = vertex_flags[v];
            uint span = max(segment_span(stride, f0, (stride > 1u && (f0 & VERTEX_HAS_NEXT) != 0u) ? vertex_flags[v + 1u] : 0u), 1u);
            uint slot = m.render.x + (payload & SEGMENT_MASK);  // the drawn-vertex slot
            ivec4 c0 = clip_data(clip[slot]), c1 = clip_data(clip[slot + span]);
            ivec2 a = c0.xy >> shift, b = c1.xy >> shift;
            int r = segment_half_width(c0.w, c1.w, shift);
            int64_t len = isqrt64(int64_t(b.x - a.x) * int64_t(b.x - a.x) + int64_t(b.y - a.y) * int64_t(b.y - a.y));
            PixelSample s = segment_pixel(a, b, uint(c0.z) & 0xFFFFu, uint(c1.z) & 0xFFFFu, r, len, int(mp.x), int(mp.y));
            if (n == 0u) near16 = s.depth16;
            cov[n] = s.coverage;
            rad[n] = mix(shaded_at(slot), shaded_at(slot + span), s.t);
            ++n;
        }
        vec4 hair = compose_pixel(n, cov, rad[0], rad[1], rad[2], float(additive) / float(COVERAGE_SCALE), ALPHA_DEGREE);
        color = hair.xyz + (1.0 - hair.w) * color;
        if (n > 0u && hair.w >= hair_depth_alpha) depth = min(depth, depth16_to_view(near16, m.depth_range));
    }
    out_color[idx] = vec4(color, 1.0);
    out_depth[idx] = depth;
}
