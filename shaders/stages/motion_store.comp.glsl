#version 460
// motion_store: this frame's post-transform vertex cache for the next frame's motion vectors,
// compressed to 2 x 16 bits (FULL_PRECISION = 0) or kept as 2 x float32.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "stages/motion_common.glsl"
layout(local_size_x = 256) in;
layout(constant_id = 0) const uint FULL_PRECISION = 0;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 2) writeonly buffer MotionCache { uint cache[]; };
layout(push_constant) uniform Push { MotionStorePush pc; };

void main() {
    uint v = gl_GlobalInvocationID.x;
    if (v >= pc.vertices) return;
    vec2 s = screen_position(frame.view_proj, positions[v].xyz, frame.screen.xy);
    if (FULL_PRECISION == 1u) {
        cache[pc.dst_offset + 2u * v] = floatBitsToUint(s.x);
        cache[pc.dst_offset + 2u * v + 1u] = floatBitsToUint(s.y);
    } else {
        cache[pc.dst_offset + v] = pack_screen16(s, frame.screen.xy);
    }
}
