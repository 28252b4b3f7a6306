#version 460
// transform: clip-space cache per vertex (reused by raster, shade, compose, motion) and
// the model's screen bounds (one atomic per subgroup).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "shared/raster_math.h"
layout(local_size_x = 256) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer Positions { vec4 positions[]; };  // xyz, radius
layout(std430, binding = 3) writeonly buffer ClipVertices { ClipVertex clip[]; };
layout(std430, binding = 4) buffer ModelScreen { ivec4 model_screen[]; };
layout(push_constant) uniform Push { ModelPush pc; };

void main() {
    ModelGpu m = models[pc.model];
    uint i = gl_GlobalInvocationID.x;
    bool in_range = i < m.vertices.y;
    ivec2 pix = ivec2(0);
    bool visible = false;
    if (in_range) {
        uint v = m.vertices.x + i;
        vec4 p = positions[v];
        vec4 c = frame.view_proj * vec4(p.xyz, 1.0);
        float z = view_depth(frame.view, p.xyz);
        // In front of the eye, at any scene scale: a fixed w threshold (it was 1e-6) dropped
        // every vertex of a scene a micrometre across. A w close to 0 may overflow ndc to inf;
        // the guard band clamps it, and the bounds below come from the clamped position.
        int valid = (c.w > 0.0 && z > 0.0) ? 1 : 0;
        vec2 ndc = valid == 1 ? c.xy / c.w : vec2(0.0);
        vec2 screen = (ndc * 0.5 + 0.5) * vec2(frame.screen.xy);
        vec2 fx = clamp(screen * float(1 << SUBPIXEL_BITS), vec2(-GUARD_BAND), vec2(GUARD_BAND));
        float zr = clamp((z - m.depth_range.x) / max(m.depth_range.y - m.depth_range.x, 1e-20), 0.0, 1.0);
        uint d16 = uint(zr * 65535.0 + 0.5);
        // LOD: a model drawn with fewer strands draws them thicker, sqrt(total / kept).
        float radius_scale = m.lod.x > 0.0 ? m.lod.x : 1.0;
        float radius_px = valid == 1 ? p.w * radius_scale * frame.eye_focal.w / z : 0.0;
        clip[m.render.x + i] = pack_clip(ivec4(int(floor(fx.x)), int(floor(fx.y)), int(d16 | (uint(valid) << 16)), floatBitsToInt(radius_px)));
        pix = ivec2(floor(fx)) >> SUBPIXEL_BITS;
        visible = valid == 1;
    }
    // Screen bounds of the valid vertices; lanes without one vote neutral values.
    ivec2 lo = subgroupMin(visible ? pix : ivec2(0x7fffffff));
    ivec2 hi = subgroupMax(visible ? pix : ivec2(-0x7fffffff));
    if (subgroupElect() && lo.x <= hi.x) {
        atomicMin(model_screen[pc.model].x, lo.x);
        atomicMin(model_screen[pc.model].y, lo.y);
        atomicMax(model_screen[pc.model].z, hi.x);
        atomicMax(model_screen[pc.model].w, hi.y);
    }
}
