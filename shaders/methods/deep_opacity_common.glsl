// deep-opacity: what every pass of the deep opacity maps shares (Yuksel and Keyser 2008,
// "Deep Opacity Maps"): the push constants, the per-frame light frame of each map, the
// projection into it, and the sampling of a segment (the depth and the accumulation passes
// must take exactly the same samples, so the first sample of a texel lies at its start depth).
#ifndef STRANDLAB_DEEP_OPACITY_COMMON
#define STRANDLAB_DEEP_OPACITY_COMMON

#include "shared/push_constants.h"
#include "shared/deep_opacity_types.h"  // DomLight, DOM_EMPTY_DEPTH
layout(push_constant) uniform Push { DomPush pc; };

const float DOM_CROSSING_SCALE = 65536.0;   // fixed point of the accumulated crossings
const uint DOM_MAX_SAMPLES = 256u;          // per segment and map

// Item index of a dispatch whose x groups overflow into z (the host splits counts beyond
// 65535 groups: see dispatch_items in methods/deep_opacity.cpp).
// (A macro: gl_WorkGroupSize is known only after the shader's local size declaration.)
#define DOM_ITEM (gl_GlobalInvocationID.x + gl_WorkGroupID.z * gl_NumWorkGroups.x * gl_WorkGroupSize.x)

// Depths are stored as order-preserving keys of their float bits (sign flips the rest), so
// that atomicMin orders negative depths too: a mesh in front of the groom's bounds.
uint dom_depth_key(float z) {
    uint b = floatBitsToUint(z);
    return (b & 0x80000000u) != 0u ? ~b : b | 0x80000000u;
}
float dom_depth_value(uint key) {
    return uintBitsToFloat((key & 0x80000000u) != 0u ? key & 0x7FFFFFFFu : ~key);
}

uint map_of_light(uint l) { return pc.map_of_light[l / 4u][l % 4u]; }

// Texel coordinates (continuous, texel i covers [i, i+1)) and depth along the light axis
// (ortho: from the bounds' near side; perspective: linear distance along the axis).
struct DomProj {
    vec2 tex;
    float depth;
    bool valid;         // false: behind a perspective light
};

DomProj dom_project(DomLight L, vec3 p) {
    DomProj r;
    vec3 d = p - L.origin_kind.xyz;
    float z = dot(d, L.axis_w.xyz);
    float a = dot(d, L.axis_u.xyz), b = dot(d, L.axis_v.xyz);
    r.valid = true;
    if (L.origin_kind.w > 0.5) {
        r.valid = z > 1e-6;
        float iz = 1.0 / max(z, 1e-6);
        a *= iz;
        b *= iz;
    }
    r.tex = vec2((a - L.axis_u.w) * L.scale.x, (b - L.axis_v.w) * L.scale.y);
    r.depth = z - L.axis_w.w;
    return r;
}

// World size of a texel (u and v) at a depth: constant for ortho, growing with distance
// for perspective.
vec2 dom_texel_size(DomLight L, float depth) {
    vec2 s = 1.0 / L.scale.xy;
    return L.origin_kind.w > 0.5 ? s * max(depth + L.axis_w.w, 1e-6) : s;
}

// Expected fibre crossings that a segment deposits per texel, in total: its area projected
// perpendicular to the light (2 r * length across the rays) over the texel's cross-section
// perpendicular to the rays (the methods' transmittance rule).
float dom_segment_crossings(DomLight L, vec3 p0, vec3 p1, float radius, float mid_depth) {
    vec3 mid = 0.5 * (p0 + p1);
    vec3 ray = L.axis_w.xyz;
    float cos_off_axis = 1.0;
    if (L.origin_kind.w > 0.5) {
        vec3 to = mid - L.origin_kind.xyz;
        ray = dot(to, to) > 1e-24 ? normalize(to) : L.axis_w.xyz;
        cos_off_axis = max(dot(ray, L.axis_w.xyz), 1e-3);
    }
    vec3 d = p1 - p0;
    float across = length(d - ray * dot(d, ray));
    vec2 ts = dom_texel_size(L, mid_depth);
    return 2.0 * radius * across / (ts.x * ts.y * cos_off_axis);
}

// Samples per segment: one per texel crossed, so that a segment leaves no gap.
uint dom_sample_count(DomProj a, DomProj b) {
    float len = length(b.tex - a.tex);
    return clamp(uint(ceil(len)), 1u, DOM_MAX_SAMPLES);
}

// Texel index of a sample, or -1 outside the map.
int dom_texel(vec2 tex, uint n) {
    ivec2 t = ivec2(floor(tex));
    if (any(lessThan(t, ivec2(0))) || any(greaterThanEqual(t, ivec2(int(n))))) return -1;
    return t.y * int(n) + t.x;
}

#endif
