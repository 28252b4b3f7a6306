// simulate: Mueller et al. 2012, "Fast Simulation of Inextensible Hair and Fur" (DFTL).
// One invocation per strand (the wavefront: several); the root is pinned to its rest
// position in head space. Where the substeps keep the strand's state (STAGED, issue 9 item 4;
// SimulationParams::state):
// 0 global memory (sim_pos, sim_vel); 1 workgroup memory; 2 the lane's private arrays, which
// the compiler may keep in per-lane memory that GPUs interleave across lanes, so that a
// warp's accesses to vertex i of its 32 strands coalesce where sim_pos's (a strand's
// vertices contiguous) touch 32 lines. Staged, each lane copies its strand's state in once
// per frame and out once. A strand longer than LANE_CAP vertices runs in global memory (the
// same arithmetic, same result). 3: the wavefront, several lanes a strand, one substep each
// (stages/simulate_wavefront.glsl). The head SDF is read from the buffer `head_sdf` (trilinear
// in the shader) or, with SDF_IMAGE defined, from the 3D image `head_sdf_image` (the texture
// unit's trilinear filter: one fetch per sample instead of eight loads). With SDF_GRADIENT the
// grid's voxels hold the distance and its gradient (DenseSdf::with_gradient), so each collision
// step takes one sample where central differences take seven.
// Per substep: predict p = x + dt v + dt^2 a (gravity, wind, air drag); follow the leader
// p_i <- p_{i-1} + L_i (p_i - p_{i-1}) / |p_i - p_{i-1}|, with the head SDF pushing p_i
// out (then projected back on the length sphere); its correction is d_i = p_i(after) - p_i(before);
// velocity v_i = (p_i - x_i - s_damping d_{i+1}) / dt (the paper's velocity correction: the leader
// takes the reaction to the correction of its follower).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_shuffle_relative : require
#include "shared/common.glsl"
#include "stages/effect_types.h"
layout(local_size_x_id = 0) in;             // strands per workgroup, the wavefront lanes (simulate.cpp picks them)
layout(constant_id = 1) const uint LANE_CAP = 1;  // vertices per lane staged; STAGED 3: lanes a strand
layout(constant_id = 2) const uint STAGED = 0;    // 1: workgroup memory, 2: private arrays, 3: wavefront
layout(constant_id = 3) const uint SDF_GRADIENT = 0;  // 1: the SDF's voxels are (distance, gradient)

// A uniform block: the loop reads some twenty of its values every step, which from a storage
// buffer are loads (reloaded after the loop's stores, which could alias them) and from the
// constant cache are operands.
layout(std140, binding = 0) uniform SimParams { SimParamsGpu prm; };
layout(std430, binding = 1) readonly buffer SimRanges { uvec2 ranges[]; };    // first vertex, count
layout(std430, binding = 2) readonly buffer SimRest { vec4 rest[]; };         // xyz rest (head space), w: rest length to previous
#ifdef SDF_IMAGE
layout(binding = 3) uniform sampler3D head_sdf_image;
#else
layout(std430, binding = 3) readonly buffer HeadSdf { float sdf[]; };  // 1 or 4 floats a voxel
#endif
layout(std430, binding = 4) buffer SimPos { vec4 sim_pos[]; };             // 2 halves (ping-pong); w: rest length (wavefront)
layout(std430, binding = 5) buffer SimVel { vec4 sim_vel[]; };
layout(std430, binding = 6) buffer Positions { vec4 positions[]; };        // world (xyz), radius (w)

// A lane's strand: position and rest length (w) as vec4, velocity as three floats (28 bytes
// a vertex keeps 32 strands of 33 vertices within 32 KiB).
const uint SHARED_CAP = STAGED == 1u ? gl_WorkGroupSize.x * LANE_CAP : 1u;
shared vec4 s_p[SHARED_CAP];
shared float s_v[SHARED_CAP * 3u];
// STAGED 2: the lane's strand in private arrays (xyz position, w rest length; velocity).
const uint PRIVATE_CAP = STAGED == 2u ? LANE_CAP : 1u;
vec4 l_p[PRIVATE_CAP];
vec3 l_v[PRIVATE_CAP];

// The state of vertex i of the lane's strand this frame: staged (workgroup memory or the
// private arrays), else the frame's half of sim_pos / sim_vel (g = dst + first + i).
// Workgroup memory is vertex-major (slot i * lanes + lane): the lanes of a warp, at the same
// vertex of their strands, touch consecutive words, where strand-major slots 33 vec4 apart
// put 8 lanes on each bank.
struct Strand { bool staged; uint lane; uint g; };
uint slot(Strand st, uint i) { return i * gl_WorkGroupSize.x + st.lane; }
vec3 get_x(Strand st, uint i) {
    if (!st.staged) return sim_pos[st.g + i].xyz;
    return STAGED == 2u ? l_p[i].xyz : s_p[slot(st, i)].xyz;
}
vec3 get_v(Strand st, uint i) {
    if (!st.staged) return sim_vel[st.g + i].xyz;
    if (STAGED == 2u) return l_v[i];
    uint k = 3u * slot(st, i);
    return vec3(s_v[k], s_v[k + 1u], s_v[k + 2u]);
}
float get_len(Strand st, uint i, uint first) {
    if (!st.staged) return rest[first + i].w;
    return STAGED == 2u ? l_p[i].w : s_p[slot(st, i)].w;
}
void set_len(Strand st, uint i, float len) {
    if (STAGED == 2u) l_p[i].w = len;
    else s_p[slot(st, i)].w = len;
}
void set_x(Strand st, uint i, vec3 x) {
    if (!st.staged) sim_pos[st.g + i] = vec4(x, 0.0);
    else if (STAGED == 2u) l_p[i].xyz = x;
    else s_p[slot(st, i)].xyz = x;
}
void set_v(Strand st, uint i, vec3 v) {
    if (!st.staged) {
        sim_vel[st.g + i] = vec4(v, 0.0);
    } else if (STAGED == 2u) {
        l_v[i] = v;
    } else {
        uint k = 3u * slot(st, i);
        s_v[k] = v.x;
        s_v[k + 1u] = v.y;
        s_v[k + 2u] = v.z;
    }
}

// sdf_sample4: (distance, gradient) with SDF_GRADIENT, (distance, 0, 0, *) without.
#ifdef SDF_IMAGE
// Clamped to the outermost texel centres, as the buffer's version clamps its grid coordinate.
vec4 sdf_sample4(vec3 p) {
    vec3 dims = vec3(prm.sdf_dims.xyz);
    vec3 u = clamp((p - prm.sdf_origin_voxel.xyz) * (1.0 / prm.sdf_origin_voxel.w), vec3(0.5), dims - 0.5);
    return textureLod(head_sdf_image, u * (1.0 / dims), 0.0);
}
#else
vec4 sdf_at(ivec3 i) {
    ivec3 d = ivec3(prm.sdf_dims.xyz);
    i = clamp(i, ivec3(0), d - 1);
    uint k = uint(i.x + d.x * (i.y + d.y * i.z));
    if (SDF_GRADIENT == 0u) return vec4(sdf[k], 0.0, 0.0, 0.0);
    return vec4(sdf[4u * k], sdf[4u * k + 1u], sdf[4u * k + 2u], sdf[4u * k + 3u]);
}
vec4 sdf_sample4(vec3 p) {
    vec3 g = clamp((p - prm.sdf_origin_voxel.xyz) * (1.0 / prm.sdf_origin_voxel.w) - 0.5, vec3(0.0),
                   vec3(prm.sdf_dims.xyz) - 1.0);
    ivec3 i0 = min(ivec3(g), ivec3(prm.sdf_dims.xyz) - 2);
    vec3 f = g - vec3(i0);
    vec4 c00 = mix(sdf_at(i0), sdf_at(i0 + ivec3(1, 0, 0)), f.x);
    vec4 c01 = mix(sdf_at(i0 + ivec3(0, 1, 0)), sdf_at(i0 + ivec3(1, 1, 0)), f.x);
    vec4 c10 = mix(sdf_at(i0 + ivec3(0, 0, 1)), sdf_at(i0 + ivec3(1, 0, 1)), f.x);
    vec4 c11 = mix(sdf_at(i0 + ivec3(0, 1, 1)), sdf_at(i0 + ivec3(1, 1, 1)), f.x);
    return mix(mix(c00, c01, f.y), mix(c10, c11, f.y), f.z);
}
#endif
float sdf_sample(vec3 p) { return sdf_sample4(p).x; }
vec3 sdf_gradient(vec3 p) {
    float h = 0.5 * prm.sdf_origin_voxel.w;
    return vec3(sdf_sample(p + vec3(h, 0, 0)) - sdf_sample(p - vec3(h, 0, 0)),
                sdf_sample(p + vec3(0, h, 0)) - sdf_sample(p - vec3(0, h, 0)),
                sdf_sample(p + vec3(0, 0, h)) - sdf_sample(p - vec3(0, 0, h)));
}
// Pushes p out to the margin along the SDF gradient (at most collision.z Newton steps). The
// first test is against the margin itself; after a step, a vertex within the tolerance of it
// (collision.y) is done: with a trilinear SDF a step lands within rounding and curvature of
// the margin, half the time just inside it, where a zero tolerance takes another step.
vec3 collide(vec3 p) {
    if (prm.sdf_dims.w == 0u) return p;
    int steps = int(prm.collision.z);
    for (int k = 0; k < steps; ++k) {
        vec4 s = sdf_sample4(p);
        float d = s.x;
        if (d >= (k == 0 ? prm.collision.x : prm.collision.y)) break;
        vec3 g = SDF_GRADIENT == 1u ? s.yzw : sdf_gradient(p);
        float gg = dot(g, g);
        if (gg < 1e-24) break;
        p += (prm.collision.x - d) * inversesqrt(gg) * g;
    }
    return p;
}
// Divisions are products with reciprocals here (inversesqrt; 1 / dt and the SDF's scales are
// uniform): a step took some twenty divisions, and without them the simulation took 0.97x the
// time on training-long and 0.99x on hero on an H200 (results/perf/h200-2026-12-24f/).
vec3 safe_dir(vec3 d) {
    float l2 = dot(d, d);
    return l2 > 1e-24 ? d * inversesqrt(l2) : vec3(0.0, -1.0, 0.0);
}
// Smooth deterministic gusts: sums of sines of position and time (no texture needed).
vec3 gust(vec3 p, float t) {
    float f = prm.wind_time.x;
    return vec3(sin(f * p.y + 1.7 * t) * cos(f * 0.7 * p.z + 0.9 * t),
                sin(f * p.z + 2.3 * t + 1.0) * cos(f * 0.8 * p.x + 1.1 * t),
                sin(f * p.x + 1.9 * t + 2.0) * cos(f * 0.9 * p.y + 1.3 * t));
}

// Vertex i's state before the step and its prediction p = x + dt v + dt^2 a, with the SDF at p
// when collision_skip tests it.
struct Ahead { vec3 x; vec3 p; float len; float d_pred; };
Ahead predict_from(vec3 x, vec3 v, float len, float t, float drag, bool skip_test) {
    float dt = prm.gravity_dt.w;
    vec3 vel = v * drag;
    vec3 a = prm.gravity_dt.xyz;
    // Without wind the gusts add exact zeros: skip their twelve sines and cosines.
    // (Added one term at a time: the sum rounds as (gravity + steady) + gusts did.)
    if (any(notEqual(prm.wind.xyz, vec3(0.0)))) {
        a += prm.wind.xyz * (1.0 + prm.wind.w * gust(x, t).x);
        a += length(prm.wind.xyz) * prm.wind.w * gust(x.zxy, t);
    }
    vec3 p = x + dt * vel + dt * dt * a;
    return Ahead(x, p, len, skip_test ? sdf_sample(p) : 0.0);
}
Ahead predict(Strand st, uint i, uint first, float t, float drag, bool skip_test) {
    return predict_from(get_x(st, i), get_v(st, i), get_len(st, i, first), t, drag, skip_test);
}
#include "stages/simulate_wavefront.glsl"

void main() {
    if (STAGED == 3u) {
        simulate_wavefront();
        return;
    }
    uint s = gl_GlobalInvocationID.x;
    if (s >= prm.counts.x) return;  // no barriers below: each lane owns its slice
    uint first = ranges[s].x, n = ranges[s].y;
    uint nv = prm.counts.y;
    // State halves: [0, nv) committed at the previous frame, [nv, 2 nv) this frame's result.
    // A new frame first commits the last result; a repeated frame re-runs from the same
    // committed state, so warm-up and timing repeats give identical results.
    uint dst = nv;
    Strand st = Strand(STAGED != 0u && n <= LANE_CAP, gl_LocalInvocationID.x, dst + first);
    float dt = prm.gravity_dt.w, inv_dt = 1.0 / dt;
    float damping = prm.wind_time.z;
    float drag = exp(-prm.wind_time.w * dt);
    mat3 rot = mat3(prm.frame_change);
    for (uint i = 0; i < n; ++i) {
        uint src = prm.counts.w == 1u ? dst + first + i : first + i;
        vec3 x = sim_pos[src].xyz, v = sim_vel[src].xyz;
        if (prm.counts.w == 1u) {
            sim_pos[first + i] = vec4(x, 0.0);
            sim_vel[first + i] = vec4(v, 0.0);
        }
        // The head joint's frame change: the hair keeps its world position and velocity
        // while head space moves under it.
        if (prm.flags.y == 1u) {
            x = (prm.frame_change * vec4(x, 1.0)).xyz;
            v = rot * v;
        }
        if (st.staged) set_len(st, i, rest[first + i].w);
        set_x(st, i, x);
        set_v(st, i, v);
    }
    const bool skip_test = prm.flags.z == 1u && prm.sdf_dims.w != 0u;  // collision_skip, below
    for (uint step = 0; step < prm.counts.z; ++step) {
        float t = prm.wind_time.y + float(step) * dt;
        vec3 root = rest[first].xyz;
        set_x(st, 0u, root);
        set_v(st, 0u, vec3(0.0));
        vec3 prev_p = root;          // p_{i-1} after the constraint
        vec3 prev_x = root;          // x_{i-1} before the step
        // A vertex's prediction does not wait on the chain (p_{i-1}): it is made one vertex
        // ahead, so its loads (and collision_skip's fetch) overlap the chain step before it.
        Ahead next = n > 1u ? predict(st, 1u, first, t, drag, skip_test) : Ahead(vec3(0.0), vec3(0.0), 0.0, 0.0);
        for (uint i = 1; i < n; ++i) {
            Ahead cur = next;
            if (i + 1u < n) next = predict(st, i + 1u, first, t, drag, skip_test);
            vec3 x = cur.x, p = cur.p;
            // collision_skip: the shader's trilinear interpolant of clamped distances changes
            // by at most sqrt(3) per unit length (each axis's slope is an average of
            // 1-Lipschitz differences), so d(p) - sqrt(3) |q - p| >= margin proves
            // d(q) >= margin, where collide(q) returns q unchanged: the same result without
            // the fetch at q, which waits on the chain.
            vec3 q = prev_p + cur.len * safe_dir(p - prev_p);
            if (!(skip_test && cur.d_pred - 1.7320508 * length(q - p) >= prm.collision.x)) q = collide(q);
            q = prev_p + cur.len * safe_dir(q - prev_p);
            vec3 d = q - p;  // d_i
            // Velocity of vertex i-1 (now that d_i is known); the root keeps zero.
            if (i > 1) set_v(st, i - 1u, ((prev_p - prev_x) - damping * d) * inv_dt);
            set_x(st, i - 1u, prev_p);
            prev_x = x;
            prev_p = q;
            if (i == n - 1) {
                set_v(st, i, (q - x) * inv_dt);
                set_x(st, i, q);
            }
        }
        set_x(st, 0u, root);
    }
    for (uint i = 0; i < n; ++i) {
        vec3 x = get_x(st, i);
        if (st.staged) {
            sim_pos[dst + first + i] = vec4(x, 0.0);
            sim_vel[dst + first + i] = vec4(get_v(st, i), 0.0);
        }
        if (prm.flags.x == 1u) positions[first + i].xyz = x;
    }
}
