// The local frames of the baked-sh method (methods/baked_sh_frame.h), shared by the bake
// (C++, rest pose) and the lookup (shaders/methods/baked_sh_frames.comp.glsl, current pose),
// so both build a vertex's frame with exactly the same arithmetic.
//
// A frame is a rotation, kept as a unit quaternion (x, y, z, w; w the scalar part), taking
// local coordinates to world coordinates. Per strand:
//  - the root frame: with FRAME_ROOT_SKIN, the root's skinned TBN (skin_binding.h: the
//    octahedral normal + tangent turned by its triangle's rotation from rest); else identity;
//  - with FRAME_TRANSPORT, segment k's frame is segment k-1's turned by the minimal rotation
//    from tangent k-1 onto tangent k (parallel transport along the polyline). The chain
//    starts at the root frame with the "reference" tangent: the rest first-segment direction
//    carried by the root frame, so at rest segment 0's frame is the root frame, and a strand
//    swinging about its root (wind) turns its frames with it;
//  - vertex i takes the frame of segment i (the last vertex that of the last segment);
//    without FRAME_TRANSPORT every vertex takes the root frame.
// Flags 0 is the identity everywhere: world-space directions, the method's original behaviour.
#ifndef STRANDLAB_STRAND_FRAME_H
#define STRANDLAB_STRAND_FRAME_H
#include "shared/prelude.h"
#ifdef __cplusplus
#include <cmath>
#define SF_FN inline
#define SF_INOUT(T) T&
SL_NAMESPACE_BEGIN
using glm::cross; using glm::dot; using glm::length; using glm::mat3; using glm::normalize;
using std::abs; using std::sqrt;
#else
#define SF_FN
#define SF_INOUT(T) inout T
#endif

SL_CONST uint FRAME_ROOT_SKIN = 1u;   // the root frame is the skinned root TBN (needs the `skinning` effect)
SL_CONST uint FRAME_TRANSPORT = 2u;   // frames are parallel-transported along the strand's segments
SL_CONST uint FRAME_ALL = 3u;

// One strand of the frame pass (buffer `baked_sh_strands`, global strand order = the
// skinning's `skin_roots` order).
struct StrandFrameGpu {
    uvec4 range;       // x: first global vertex, y: vertex count
    vec4 reference;    // xyz: the rest first-segment direction in the root's rest frame (unit)
};

SF_FN vec4 quat_identity() { return vec4(0.0f, 0.0f, 0.0f, 1.0f); }

SF_FN vec4 quat_mul(vec4 a, vec4 b) {
    vec3 av = vec3(a), bv = vec3(b);
    vec3 v = a.w * bv + b.w * av + cross(av, bv);
    return vec4(v.x, v.y, v.z, a.w * b.w - dot(av, bv));
}

// q v q^-1 for a unit quaternion.
SF_FN vec3 quat_rotate(vec4 q, vec3 v) {
    vec3 u = vec3(q);
    return v + 2.0f * cross(u, cross(u, v) + q.w * v);
}

// q^-1 v q: world to local.
SF_FN vec3 quat_rotate_inverse(vec4 q, vec3 v) { return quat_rotate(vec4(-q.x, -q.y, -q.z, q.w), v); }

// The minimal rotation taking unit a onto unit b (half-way quaternion). Opposite vectors
// (a hairpin) have no unique one: a half turn about an axis perpendicular to a.
SF_FN vec4 quat_between(vec3 a, vec3 b) {
    float d = dot(a, b);
    if (d < -0.999999f) {
        vec3 axis = abs(a.x) > 0.5f ? vec3(-a.y, a.x, 0.0f) : vec3(0.0f, -a.z, a.y);
        axis = normalize(axis);
        return vec4(axis.x, axis.y, axis.z, 0.0f);
    }
    vec3 c = cross(a, b);
    return normalize(vec4(c.x, c.y, c.z, 1.0f + d));
}

// The quaternion of an orthonormal frame (columns: local x, y, z in world coordinates);
// Shepperd's method: the branch on the largest diagonal term keeps the square root away from 0.
SF_FN vec4 quat_from_frame(mat3 m) {
    // m[c][r]: column c, row r (GLSL and GLM alike).
    float tr = m[0][0] + m[1][1] + m[2][2];
    vec4 q;
    if (tr > 0.0f) {
        float s = 2.0f * sqrt(tr + 1.0f);
        q = vec4((m[1][2] - m[2][1]) / s, (m[2][0] - m[0][2]) / s, (m[0][1] - m[1][0]) / s, 0.25f * s);
    } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
        float s = 2.0f * sqrt(1.0f + m[0][0] - m[1][1] - m[2][2]);
        q = vec4(0.25f * s, (m[1][0] + m[0][1]) / s, (m[2][0] + m[0][2]) / s, (m[1][2] - m[2][1]) / s);
    } else if (m[1][1] > m[2][2]) {
        float s = 2.0f * sqrt(1.0f + m[1][1] - m[0][0] - m[2][2]);
        q = vec4((m[1][0] + m[0][1]) / s, 0.25f * s, (m[2][1] + m[1][2]) / s, (m[2][0] - m[0][2]) / s);
    } else {
        float s = 2.0f * sqrt(1.0f + m[2][2] - m[0][0] - m[1][1]);
        q = vec4((m[2][0] + m[0][2]) / s, (m[2][1] + m[1][2]) / s, 0.25f * s, (m[0][1] - m[1][0]) / s);
    }
    return normalize(q);
}

// One step of the transport: the previous segment's frame q (tangent t_prev) turned onto the
// segment x0 -> x1, whose direction becomes t_prev. A degenerate segment (shorter than 1e-9
// scene units: its direction is rounding noise) keeps both.
SF_FN vec4 strand_frame_step(vec4 q, SF_INOUT(vec3) t_prev, vec3 x0, vec3 x1) {
    vec3 s = x1 - x0;
    float l = length(s);
    if (!(l > 1e-9f)) return q;
    vec3 t = s / l;
    vec4 r = normalize(quat_mul(quat_between(t_prev, t), q));  // renormalized: no drift along long strands
    t_prev = t;
    return r;
}

#ifdef __cplusplus
SL_NAMESPACE_END
#endif
#undef SF_FN
#undef SF_INOUT
#endif
