// Shared by motion.comp.glsl and motion_store.comp.glsl: a vertex's screen position (pixels,
// full precision) and the compressed cache entry (the talk: the first two components of the
// post-transform position, 2 bytes each: NDC x, y in [-1, 1] as unorm16).
#ifndef STRANDLAB_MOTION_COMMON
#define STRANDLAB_MOTION_COMMON
vec2 screen_position(mat4 view_proj, vec3 p, uvec2 res) {
    vec4 c = view_proj * vec4(p, 1.0);
    vec2 ndc = c.w > 1e-6 ? c.xy / c.w : vec2(0.0);
    return (ndc * 0.5 + 0.5) * vec2(res);
}
uint pack_screen16(vec2 screen, uvec2 res) { return packUnorm2x16(clamp(screen / vec2(res), 0.0, 1.0)); }
vec2 unpack_screen16(uint p, uvec2 res) { return unpackUnorm2x16(p) * vec2(res); }
#endif
