// Transparent objects besides hair in the composition (the talk, "Composition": hair is "any
// other transparent geometry", drawn back to front with it). Glass panes and particle
// billboards are quads (centre and two orthogonal half-extent axes) that show an unlit
// radiance with an opacity. Shared by the GPU compositor, the CPU one and the path tracer,
// so all three see the same geometry and opacity.
#ifndef STRANDLAB_TRANSPARENT_MATH_H
#define STRANDLAB_TRANSPARENT_MATH_H
#include "shared/prelude.h"
#ifdef __cplusplus
#include <cmath>
#define SL_FN4 inline
SL_NAMESPACE_BEGIN
using glm::clamp; using glm::cross; using glm::dot; using glm::normalize; using std::abs;
#else
#define SL_FN4
#endif

SL_CONST uint TRANSPARENT_GLASS = 0u;     // a rectangle of uniform opacity
SL_CONST uint TRANSPARENT_PARTICLE = 1u;  // a disk facing the camera, opacity falling off to its rim

// Items of the compose pass (buffer `compose_items`: one uvec4 header, x: item count,
// y: floatBits(hair depth alpha); then one uvec4 per item, back to front).
SL_CONST uint COMPOSE_HAIR = 0u;          // y: model slot
SL_CONST uint COMPOSE_TRANSPARENT = 1u;   // y: first quad, z: quad count (a particle system's, far to near)

struct TransparentGpu {
    vec4 center;   // xyz: centre (world); w: kind (TRANSPARENT_*)
    vec4 axis_u;   // xyz: half-extent vector (world); w: soft-blend distance (0: a hard depth test)
    vec4 axis_v;   // xyz: half-extent vector (world), orthogonal to axis_u
    vec4 color;    // rgb: radiance shown at full opacity; a: opacity
    ivec4 screen;  // pixel bounds on screen (min x, min y, max x, max y), for early reject
};

struct QuadHit {
    float t;       // ray parameter; < 0: no hit
    float alpha;   // opacity at the hit
};

// The ray o + t d (t > 0) against quad q, from either side.
SL_FN4 QuadHit quad_hit(TransparentGpu q, vec3 o, vec3 d) {
    QuadHit h;
    h.t = -1.0f;
    h.alpha = 0.0f;
    vec3 u = vec3(q.axis_u), v = vec3(q.axis_v), c = vec3(q.center);
    vec3 n = cross(u, v);
    float dn = dot(d, n);
    if (abs(dn) <= 1e-12f * dot(n, n)) return h;  // parallel to the plane
    float t = dot(c - o, n) / dn;
    if (!(t > 0.0f)) return h;
    vec3 p = o + t * d - c;
    float a = dot(p, u) / dot(u, u), b = dot(p, v) / dot(v, v);
    float alpha = q.color.w;
    if (uint(q.center.w) == TRANSPARENT_PARTICLE) {
        float r2 = a * a + b * b;
        if (r2 >= 1.0f) return h;
        alpha *= (1.0f - r2) * (1.0f - r2);  // smooth to zero at the rim
    } else if (abs(a) > 1.0f || abs(b) > 1.0f) {
        return h;
    }
    h.t = t;
    h.alpha = alpha;
    return h;
}

// Soft particles (Lorach 2007, "Soft Particles", NVIDIA whitepaper): the layer fades in over
// `softness` of depth in front of what lies behind it, so it never shows a hard intersection
// line with geometry. softness 0: a plain depth test.
SL_FN4 float soft_fade(float behind_depth, float depth, float softness) {
    if (!(softness > 0.0f)) return behind_depth > depth ? 1.0f : 0.0f;
    return clamp((behind_depth - depth) / softness, 0.0f, 1.0f);
}

// The camera ray's direction through a point of the screen (pixels, top-left origin), as the
// path tracer's camera_ray: unproject a mid-depth point of Vulkan clip space.
SL_FN4 vec3 screen_ray(mat4 inv_view_proj, vec3 eye, vec2 pixel, vec2 resolution) {
    vec2 ndc = 2.0f * pixel / resolution - 1.0f;
    vec4 q = inv_view_proj * vec4(ndc.x, ndc.y, 0.5f, 1.0f);
    return normalize(vec3(q) / q.w - eye);
}

#ifdef __cplusplus
SL_NAMESPACE_END
#endif
#endif
