#version 460
// deep-opacity, dom_depth (first dispatch): the light frame of every map for this frame,
// fitted to the union of the grooms' world bounds: an orthographic box for directional
// lights (environment directions included), a perspective frustum for point and spot
// lights aimed at the bounds' centre (one map per light: a light inside the bounds sees
// only a 150-degree cone of them; a cube map would be needed for the rest).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "methods/deep_opacity_common.glsl"
layout(local_size_x = 16) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) writeonly buffer DomLights { DomLight dom_lights[]; };

void main() {
    uint map = gl_GlobalInvocationID.x;
    if (map >= pc.dims.z) return;
    uint light = 0u;
    for (uint l = 0u; l < pc.extra.y; ++l)
        if (map_of_light(l) == map) light = l;
    LightGpu lg = frame.light[light];

    vec3 lo = vec3(1e30), hi = vec3(-1e30);
    for (uint m = 0u; m < frame.screen.w; ++m) {
        lo = min(lo, models[m].bounds_lo.xyz);
        hi = max(hi, models[m].bounds_hi.xyz);
    }
    if (any(greaterThan(lo, hi))) { lo = vec3(-1.0); hi = vec3(1.0); }
    vec3 centre = 0.5 * (lo + hi);
    float radius = max(length(hi - lo) * 0.5, 1e-6);
    // A pad of half a percent keeps the outermost samples inside the map.
    lo -= vec3(radius * 0.005);
    hi += vec3(radius * 0.005);

    uint type = uint(lg.direction_type.w) & 255u;
    bool persp = type != LIGHT_DIRECTIONAL;
    vec3 origin = persp ? lg.position_cos.xyz : centre;
    vec3 w = persp ? centre - origin : lg.direction_type.xyz;
    w = dot(w, w) > 1e-24 ? normalize(w) : vec3(0.0, -1.0, 0.0);
    vec3 helper = abs(w.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 u = normalize(cross(helper, w));
    vec3 v = cross(w, u);

    vec2 ab_lo = vec2(1e30), ab_hi = vec2(-1e30);
    float z_lo = 1e30, z_hi = -1e30;
    bool wide = false;
    const float max_tan = 3.73;  // tan(75 degrees)
    for (int c = 0; c < 8; ++c) {
        vec3 p = vec3((c & 1) != 0 ? hi.x : lo.x, (c & 2) != 0 ? hi.y : lo.y, (c & 4) != 0 ? hi.z : lo.z);
        vec3 d = p - origin;
        float z = dot(d, w);
        vec2 ab = vec2(dot(d, u), dot(d, v));
        if (persp) {
            if (z < 1e-3 * radius) wide = true;
            ab /= max(z, 1e-3 * radius);
        }
        ab_lo = min(ab_lo, ab);
        ab_hi = max(ab_hi, ab);
        z_lo = min(z_lo, z);
        z_hi = max(z_hi, z);
    }
    if (persp) {
        if (wide) { ab_lo = vec2(-max_tan); ab_hi = vec2(max_tan); }
        ab_lo = max(ab_lo, vec2(-max_tan));
        ab_hi = min(ab_hi, vec2(max_tan));
        z_lo = max(z_lo, 0.0);
    }
    vec2 span = max(ab_hi - ab_lo, vec2(1e-9));
    float extent = max(z_hi - z_lo, 1e-6);
    float n = float(pc.dims.x);

    DomLight L;
    L.origin_kind = vec4(origin, persp ? 1.0 : 0.0);
    L.axis_u = vec4(u, ab_lo.x);
    L.axis_v = vec4(v, ab_lo.y);
    // Ortho depth starts at the bounds' near side; perspective depth is the distance along the axis.
    L.axis_w = vec4(w, persp ? 0.0 : z_lo);
    L.scale = vec4(n / span, extent, max(pc.knobs.x * extent, 1e-9));
    L.pad = vec4(0.0);
    dom_lights[map] = L;
}
