// Reading the density volume (shaders/methods/density_grid.h) from GLSL: trilinear samples
// and the interval of a ray over which they can be non-zero. Define DENSITY_BINDING to have
// the volume declared at that binding: the buffer `density`, or with DENSITY_ATLAS defined
// its 3D image `density_atlas` (each grid at its atlas_origin). Otherwise include after
// declaring one of them yourself. Define DENSITY_TRANSMITTANCE, with `frame`, `models` and
// `grids` declared before the include, to have density_transmittance.
#ifndef STRANDLAB_DENSITY_SAMPLE_GLSL
#define STRANDLAB_DENSITY_SAMPLE_GLSL
#include "methods/density_grid.h"

#ifdef DENSITY_BINDING
#ifdef DENSITY_ATLAS
layout(binding = DENSITY_BINDING) uniform sampler3D density_atlas;
#else
layout(std430, binding = DENSITY_BINDING) readonly buffer Density { float density[]; };
#endif
#endif

// density_coord(g, p): where density_fetch reads p's density, an affine function of p, so a
// march steps its coordinate by one addition a sample (no per-sample divisions).
#ifdef DENSITY_ATLAS
// The texture unit's trilinear filter (8 bits of sub-texel weight on most GPUs). Texels no
// grid owns are 0 and the border is transparent black, so outside a grid's outermost
// centres' neighbours this is 0 as the buffer's version is. In units of density_unit(g):
// the image holds density x voxel size (methods/density_atlas.glsl).
vec3 density_coord(DensityGridGpu g, vec3 p) {  // normalized texture coordinates
    vec3 u = (p - g.origin_voxel.xyz) / g.origin_voxel.w;  // voxel centres at integer + 0.5, as texel centres
    return (vec3(g.atlas_origin.xyz) + u) / vec3(textureSize(density_atlas, 0));
}
float density_fetch(DensityGridGpu g, vec3 c) { return textureLod(density_atlas, c, 0.0).r; }
// At mip level `lod` (the image's levels: each the mean of 2x2x2 texels of the one above):
// blending the two nearest levels, or with `blend` false the nearest alone (round: one
// trilinear fetch, not two; 0.51x volume-raymarch's cone march on hero on an H100,
// results/perf/h100-2026-12-25/).
float density_fetch_lod(DensityGridGpu g, vec3 c, float lod, bool blend) {
    return textureLod(density_atlas, c, blend ? lod : round(lod)).r;
}
// The same fetch's two channels where the image has them (a cone_model with the variance:
// methods/density_atlas.glsl): the mean density and the mean of its square.
vec2 density_fetch_moments(DensityGridGpu g, vec3 c, float lod, bool blend) {
    return textureLod(density_atlas, c, blend ? lod : round(lod)).rg;
}
float density_unit(DensityGridGpu g) { return 1.0 / g.origin_voxel.w; }
#else
float density_voxel(DensityGridGpu g, ivec3 c) {
    if (any(lessThan(c, ivec3(0))) || any(greaterThanEqual(c, ivec3(g.dims_offset.xyz)))) return 0.0;
    uvec3 u = uvec3(c);
    return density[g.dims_offset.w + u.x + g.dims_offset.x * (u.y + g.dims_offset.y * u.z)];
}
vec3 density_coord(DensityGridGpu g, vec3 p) { return (p - g.origin_voxel.xyz) / g.origin_voxel.w - 0.5; }
// Trilinear between voxel centres (c: voxel units, centres at integers); zero beyond the
// outermost centres' neighbours.
float density_fetch(DensityGridGpu g, vec3 u) {
    vec3 b = floor(u);
    vec3 f = u - b;
    ivec3 c = ivec3(b);
    float c00 = mix(density_voxel(g, c), density_voxel(g, c + ivec3(1, 0, 0)), f.x);
    float c10 = mix(density_voxel(g, c + ivec3(0, 1, 0)), density_voxel(g, c + ivec3(1, 1, 0)), f.x);
    float c01 = mix(density_voxel(g, c + ivec3(0, 0, 1)), density_voxel(g, c + ivec3(1, 0, 1)), f.x);
    float c11 = mix(density_voxel(g, c + ivec3(0, 1, 1)), density_voxel(g, c + ivec3(1, 1, 1)), f.x);
    return mix(mix(c00, c10, f.y), mix(c01, c11, f.y), f.z);
}
float density_unit(DensityGridGpu g) { return 1.0; }  // density_fetch's value in fibre area per volume
float density_fetch_lod(DensityGridGpu g, vec3 u, float lod, bool blend) { return density_fetch(g, u); }  // one level
vec2 density_fetch_moments(DensityGridGpu g, vec3 u, float lod, bool blend) {  // no variance at one level
    float d = density_fetch(g, u);
    return vec2(d, d * d);
}
#endif

// [t0, t1] of the ray o + t d (t >= 0) inside the box where samples can be non-zero: the
// grid's box grown by half a voxel, so a march across it integrates every voxel's full
// trilinear footprint. Empty when t1 <= t0.
vec2 density_ray_interval(DensityGridGpu g, vec3 o, vec3 d) {
    float h = 0.5 * g.origin_voxel.w;
    vec3 lo = g.origin_voxel.xyz - h, hi = g.origin_voxel.xyz + vec3(g.dims_offset.xyz) * g.origin_voxel.w + h;
    // Axis-parallel rays: a tiny component instead of 0 keeps 0 * inf (NaN) out of the slabs.
    vec3 inv = 1.0 / mix(d, vec3(1e-30), lessThan(abs(d), vec3(1e-30)));
    vec3 ta = (lo - o) * inv, tb = (hi - o) * inv;
    vec3 tmin = min(ta, tb), tmax = max(ta, tb);
    float t0 = max(max(tmin.x, tmin.y), max(tmin.z, 0.0));
    float t1 = min(min(tmax.x, tmax.y), tmax.z);
    return vec2(t0, t1);
}

// A cone sample's density in the march's sum (cone_model: methods/density_grid.h): with
// DENSITY_CONE_MEAN the mean m; otherwise the density whose transmittance over the sample's
// step is the cone's mean transmittance when the density across the cone, of mean m and
// variance v = q - m^2 (q: the mean square), is distributed as a gamma or a two-point
// distribution. k: the fibre's -ln t times the sample's crossings per unit of density, so a
// density X transmits exp(-k X).
// Gamma: E[exp(-k X)] = (1 + k v / m)^(-m^2 / v) (its Laplace transform), an effective density
// m ln(1 + x) / x with x = k v / m: m as v -> 0, below m otherwise (Jensen: the mean's
// exp is the darkest any spread gives).
// Two-point: no fibres with probability 1 - p and m + v / m with p = m^2 / (m^2 + v) (a clump
// and a gap of the same mean and variance): E = 1 - p (1 - exp(-k (m + v / m))).
float cone_sample_density(vec2 mq, float k, uint model) {
    float m = mq.x, v = mq.y - m * m;  // half-float rounding can make v slightly negative: no spread
    if (model == DENSITY_CONE_MEAN || !(m > 0.0) || !(v > 0.0) || !(k > 0.0)) return m;
    if (model == DENSITY_CONE_GAMMA) {
        float x = k * v / m;
        return m * (x < 1e-3 ? 1.0 - x * (0.5 - x / 3.0) : log(1.0 + x) / x);  // series where log(1 + x) rounds
    }
    float p = m * m / (m * m + v), u = k * (m + v / m);
    float y = p * (u < 1e-3 ? u * (1.0 - 0.5 * u) : 1.0 - exp(-u));  // 1 - E, without 1 - exp's rounding
    return (y < 1e-3 ? y * (1.0 + 0.5 * y) : -log(1.0 - y)) / k;
}

// One sample of a march at coordinate c: the ray's own density without a cone; with one, at
// mip level `lod` through the cone model (k: cone_sample_density's).
float density_march_sample(DensityGridGpu g, vec3 c, bool cone, float lod, bool blend, uint model, float k) {
    if (!cone) return density_fetch(g, c);
    if (model == DENSITY_CONE_MEAN) return density_fetch_lod(g, c, lod, blend);
    return cone_sample_density(density_fetch_moments(g, c, lod, blend), k, model);
}

#ifdef DENSITY_TRANSMITTANCE
// Samples a march takes between early-stop tests (glslang -DMARCH_BATCH=N overrides it, as
// experiments/device/shader_set.sh does). 4 on an NVIDIA H200: volume-raymarch's march on
// every segment of hero 3.096 -> 2.093 ms, probes' trace 3.762 -> 3.184 (2: 2.443 / 3.184;
// 8: 2.354 / 3.700), results/perf/h200-2026-12-24h/. A CPU, which waits for no fetch, pays
// for the extra samples instead: 1.11x on lavapipe (results/perf/lavapipe-2026-12-24-march/).
#ifndef MARCH_BATCH
#define MARCH_BATCH 4
#endif
// Transmittance from p along w up to t_max through every groom's grid: prod_g t_g^tau_g
// (tau_g: expected fibre crossings, `steps` samples from start_offset voxels off p to where
// the ray leaves the grid). Steps grow linearly away from p by `growth` in [0, 1]: sample k
// lies at x (1 - growth + growth x / steps) dt, x = k + offset, weighted by its step's length
// (1 - growth + 2 growth x / steps) dt. 0: even steps; 1: the first step shrinks to 0 and the
// last is twice the mean, so the samples crowd towards p, where the hair around a vertex is
// densest. With early_stop a march ends once its result would round to 0 in 8 bits (dense
// hair: most rays end early) and the result is 0. With cone > 0 (and the atlas's mip levels)
// the ray stands for a cone whose width at distance t is cone x t: a sample reads the mip
// level whose texels are that wide (cone tracing: Crassin et al. 2011, "Interactive Indirect
// Illumination Using Voxel Cone Tracing"), the mean density across the cone instead of the
// axis's, from a level that fits in a cache (the nearest level, or with cone_blend the two
// nearest blended), turned into the cone's transmittance by cone_model (cone_sample_density:
// the mean alone, or with the image's second channel its variance too); 0 reads level 0
// (the same bits as before).
float density_transmittance(vec3 p, vec3 w, float t_max, uint steps, float offset, bool early_stop, float start_offset,
                            float growth, float cone, bool cone_blend, uint cone_model) {
    float T = 1.0;
    for (uint s = 0u; s < frame.screen.w; ++s) {
        DensityGridGpu g = grids[models[s].vertices.w];
        vec2 t = density_ray_interval(g, p, w);
        float t0 = max(t.x, start_offset * g.origin_voxel.w), t1 = min(t.y, t_max);
        if (!(t1 > t0)) continue;
        float dt = (t1 - t0) / float(steps), sum = 0.0, t_fibre = models[s].shadow.x;
        float crossings_per_sum = dt * density_unit(g);
        float sum_cut = early_stop && t_fibre < 1.0 ? log(0.5 / 255.0 / T) / (log(t_fibre) * crossings_per_sum) : 1e30;
        // Sample k at c0 + s_k dc: the coordinate is affine in p.
        vec3 c0 = density_coord(g, p + w * t0), dc = density_coord(g, p + w * (t0 + dt)) - c0;
        uint k = 0u;
        // MARCH_BATCH samples between tests keep that many fetches in flight; samples past
        // the cut only darken a result that already rounds to 0, so every byte is as with 1.
        // growth 0 gives x and 1 exactly: the even march's bits.
        float a = 1.0 - growth, b = growth / float(steps);
        // Sample x's level: log2(cone (t0 + s dt) / voxel), s = x (a + b x) its steps from t0.
        float lod_bias = cone > 0.0 ? log2(cone / g.origin_voxel.w) : 0.0;
        // cone_sample_density's k per unit of a sample's weight.
        float k_unit = cone_model != DENSITY_CONE_MEAN && t_fibre < 1.0 ? -log(t_fibre) * crossings_per_sum : 0.0;
        for (; k + MARCH_BATCH <= steps && sum <= sum_cut; k += MARCH_BATCH)
            for (uint i = 0u; i < MARCH_BATCH; ++i) {
                float x = float(k + i) + offset, s = x * (a + b * x), wt = a + 2.0 * b * x;
                sum += wt * density_march_sample(g, c0 + s * dc, cone > 0.0, log2(t0 + s * dt) + lod_bias, cone_blend,
                                                 cone_model, k_unit * wt);
            }
        for (; k < steps && sum <= sum_cut; ++k) {
            float x = float(k) + offset, s = x * (a + b * x), wt = a + 2.0 * b * x;
            sum += wt * density_march_sample(g, c0 + s * dc, cone > 0.0, log2(t0 + s * dt) + lod_bias, cone_blend,
                                             cone_model, k_unit * wt);
        }
        T *= crossings_to_transmittance(sum * crossings_per_sum, t_fibre);
        if (early_stop && T < 0.5 / 255.0) return 0.0;
    }
    return T;
}
#endif
#endif
