#version 460
// motion: per hair pixel, the motion vector (current minus previous screen position, pixels)
// of the front sample: layer 0 of the nearest model covering the pixel, its segment, and t
// the pixel centre's projection on the segment. Previous positions come from last frame's
// compressed cache (motion_store). Output `motion`: xy motion, z the segment's first vertex
// (global index), w t in [0, 1]; w = -1 where no hair.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "shared/atlas.glsl"
#include "stages/motion_common.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const uint FULL_PRECISION = 0;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer Atlas { uint atlas[]; };
layout(std430, binding = 3) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 4) readonly buffer MotionCache { uint cache[]; };
layout(std430, binding = 5) writeonly buffer Motion { vec4 motion[]; };
layout(std430, binding = 6) readonly buffer ModelAtlas { ModelAtlasGpu model_atlas[]; };
layout(push_constant) uniform Push { MotionPush pc; };

vec2 previous(uint v, vec2 current) {
    if (pc.has_prev == 0u) return current;
    if (FULL_PRECISION == 1u)
        return vec2(uintBitsToFloat(cache[pc.prev_offset + 2u * v]), uintBitsToFloat(cache[pc.prev_offset + 2u * v + 1u]));
    return unpack_screen16(cache[pc.prev_offset + v], frame.screen.xy);
}

void main() {
    uvec2 pix = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(pix, frame.screen.xy))) return;
    uint idx = pix.y * frame.screen.x + pix.x;
    int seg = -1;
    for (uint mi = 0; mi < frame.screen.w; ++mi) {
        ModelAtlasGpu place = model_atlas[mi];
        if (place.atlas.z == 0u) continue;
        uvec2 mp = pix >> place.atlas.y;
        uvec2 t = mp / ATLAS_TILE;
        if (any(lessThan(t, place.tile_rect.xy)) || any(greaterThanEqual(t, place.tile_rect.xy + place.tile_rect.zw))) continue;
        uint payload = atlas[atlas_pixel(place, mp)];
        if (payload != PAYLOAD_EMPTY) seg = int(models[mi].vertices.x + (payload & SEGMENT_MASK));  // nearer models come later
    }
    if (seg < 0) {
        motion[idx] = vec4(0.0, 0.0, 0.0, -1.0);
        return;
    }
    uint v = uint(seg);
    vec2 a = screen_position(frame.view_proj, positions[v].xyz, frame.screen.xy);
    vec2 b = screen_position(frame.view_proj, positions[v + 1u].xyz, frame.screen.xy);
    vec2 e = b - a;
    float l2 = dot(e, e);
    float t = l2 > 0.0 ? clamp(dot(vec2(pix) + 0.5 - a, e) / l2, 0.0, 1.0) : 0.0;
    vec2 cur = mix(a, b, t);
    vec2 prev = mix(previous(v, a), previous(v + 1u, b), t);
    motion[idx] = vec4(pc.has_prev == 0u ? vec2(0.0) : cur - prev, float(v), t);
}
