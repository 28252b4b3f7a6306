// Push-constant blocks shared by C++ (the dispatching passes) and GLSL, defined once. A shader
// declares `layout(push_constant) uniform Push { XPush pc; };`; gpu::bind_program refuses a
// push whose size differs from the block's (read from the SPIR-V). Scalars only, or uvec4/vec4
// only, so std430 and C++ agree (prelude.h).
#ifndef STRANDLAB_PUSH_CONSTANTS_H
#define STRANDLAB_PUSH_CONSTANTS_H
#include "shared/prelude.h"

SL_NAMESPACE_BEGIN

// One model's dispatch: transform, cull, sort_scatter, vertex_list, shade, density_splat.
struct ModelPush {
    uint model;
};

// raster.comp.glsl.
struct RasterPush {
    uint model;
    uint atlas_pixels;
};

// raster_sol.comp.glsl (bench: the speed-of-light replay of captured fragments).
struct RasterSolPush {
    uint atlas_pixels;
    uint count;
};

// compose.comp.glsl.
struct ComposePush {
    uint atlas_pixels;
};

// motion.comp.glsl.
struct MotionPush {
    uint atlas_pixels;
    uint prev_offset;
    uint has_prev;
};

// motion_store.comp.glsl.
struct MotionStorePush {
    uint vertices;
    uint dst_offset;
};

// skin.comp.glsl.
struct SkinPush {
    uint vertices;
    uint sim_offset;
};

// skin_shadows.comp.glsl.
struct SkinShadowsPush {
    float start_offset;
    float ao_distance;
};

// density_resolve.comp.glsl.
struct DensityResolvePush {
    uint grid;
};

// volume_raymarch_lights.comp.glsl.
struct RaymarchPush {
    uint model;
    float start_offset;
};

// probes_trace.comp.glsl.
struct ProbesTracePush {
    uint first_probe;
    uint probe_count;
    uint seed;
    float sharpness;
    float start_offset;
};

// probes_list.comp.glsl.
struct ProbesListPush {
    uint probe_total;
    uint lanes;       // probes_trace's lanes a probe (its `trace_lanes`)
    uint row_groups;  // groups a row of the trace's dispatch (PROBES_LIST_ROW; fewer to test rows)
};

// probes_lookup.comp.glsl (and probes_mark.comp.glsl).
struct ProbesLookupPush {
    uint model;
    uint probe_total;
    float sharpness;
};

// baked_sh_frames.comp.glsl.
struct BakedShFramesPush {
    uint strands;
};

// baked_sh_visibility.comp.glsl. size: the order (sh, zonal) or the lobe count (sg); sharpness: sg only.
struct BakedShVisibilityPush {
    uint model;
    uint size;
    float sharpness;
};

// baked_rebake_trace.comp.glsl.
struct RebakeTracePush {
    uint first, count, vertices, rays;
    uint order, seed_lo, seed_hi, pad;
    float miss_bias, mesh_crossings, window1, window2;  // window: SH band 1 and 2 factors
};

// baked_rebake_bounds.comp.glsl.
struct RebakeBoundsPush {
    uint vertices;
    uint mesh_vertices;
};

// baked_rebake_count.comp.glsl and baked_rebake_scatter.comp.glsl.
struct RebakeItemsPush {
    uint vertices;
    uint triangles;
};

// baked_rebake_scan.comp.glsl.
struct RebakeScanPush {
    uint phase;
};

SL_CONST uint DOM_NO_MAP = 0xFFFFFFFFu;  // DomPush.map_of_light of an unshadowed light

// Every deep_opacity_*.comp.glsl (methods/deep_opacity_common.glsl).
struct DomPush {
    uvec4 dims;               // x: map size N, y: layers, z: maps, w: items of this dispatch
    uvec4 extra;              // x: model (lookup), y: light count
    vec4 knobs;               // x: layer spacing (fraction of the depth extent), y: mesh bias (texels)
    uvec4 map_of_light[4];    // map index of light l (16 entries), DOM_NO_MAP when unshadowed
};

SL_NAMESPACE_END

#ifdef __cplusplus
// glm vectors align to 4 bytes in C++, 16 in std430: pin the offsets of the blocks with vectors
// (a scalar added before them would shift only the C++ side).
#include <cstddef>
static_assert(sizeof(strandlab::shader::DomPush) == 112 && offsetof(strandlab::shader::DomPush, map_of_light) == 48);
static_assert(sizeof(strandlab::shader::RebakeTracePush) == 48 &&
              offsetof(strandlab::shader::RebakeTracePush, miss_bias) == 32);  // `pad` keeps the floats at 32
#endif
#endif
