// Structs and constants shared by C++ (pipeline/stages) and GLSL (shaders/), defined once.
#ifndef STRANDLAB_GPU_TYPES_H
#define STRANDLAB_GPU_TYPES_H
#include "shared/prelude.h"

SL_NAMESPACE_BEGIN

SL_CONST uint MAX_LIGHTS = 16;          // scene lights plus the environment's directions
SL_CONST uint ENV_DIRECTIONS = 8;       // a uniform environment is shaded as this many directional lights
SL_CONST uint ATLAS_TILE = 32;          // visibility atlas tile side, pixels
SL_CONST uint ATLAS_LAYERS = 3;         // depth-ordered payload layers
SL_CONST uint SEGMENT_BITS = 22;        // payload: 22-bit segment index | 10-bit depth
SL_CONST uint SEGMENT_MASK = 0x3FFFFFu;
SL_CONST uint DEPTH_BITS = 10;
SL_CONST uint PAYLOAD_EMPTY = 0xFFFFFFFFu;
SL_CONST uint SUBPIXEL_BITS = 4;        // screen positions are fixed point, 1/16 pixel
SL_CONST uint COVERAGE_SCALE = 4096;    // additive coverage is stored as fixed point
SL_CONST int GUARD_BAND = 16384 * 16;   // |fixed-point screen coordinate| is clamped to this

// Per-vertex flags (buffer `vertex_flags`).
SL_CONST uint VERTEX_HAS_NEXT = 1u;     // the segment (v, v+1) exists
SL_CONST uint VERTEX_HAS_PREV = 2u;
SL_CONST uint VERTEX_ODD = 4u;          // odd index inside its strand (every-other-vertex LOD skips it)

// Culling and sorting (stages/cull.comp.glsl, sort_*.comp.glsl).
SL_CONST uint OCCLUSION_BLOCK = 16;     // the occlusion depth is the mesh depth downscaled 16x (max per block)
SL_CONST uint SORT_BUCKET = 32;         // screen bucket side of the counting sort, pixels (never downscaled)
// The vertex list (pipeline/stages/vertex_list.h): shade and the methods' per-vertex passes
// run over the listed vertices only, in groups of VERTEX_LIST_GROUP lanes (indirect dispatch;
// 128 keeps a model of 2^22 vertices within the 65535 groups every device dispatches).
SL_CONST uint VERTEX_LIST_GROUP = 128;
SL_CONST uint VERTEX_LIST_ALL = 0u;      // every vertex of the drawn prefix (per-vertex metrics)
SL_CONST uint VERTEX_LIST_DRAWN = 1u;    // endpoints of drawn segments of drawn models (LOD stride)
SL_CONST uint VERTEX_LIST_VISIBLE = 2u;  // endpoints of the segments that survived culling
SL_CONST uint CULL_FRUSTUM = 1u;        // FrameGpu.cull.x flags
SL_CONST uint CULL_OCCLUSION = 2u;
SL_CONST uint CULL_HAT = 4u;            // the hat is worn this frame
SL_CONST uint MAX_ATLAS_SHIFT = 4;      // atlas_alloc downscales a model's space at most 16x

// Light types in LightGpu.direction_type.w.
SL_CONST uint LIGHT_DIRECTIONAL = 0;
SL_CONST uint LIGHT_POINT = 1;
SL_CONST uint LIGHT_SPOT = 2;
SL_CONST uint LIGHT_ENV_FLAG = 256u;   // type bit 8: one of the uniform environment's directions
SL_CONST uint LIGHT_TYPE_MASK = 255u;

struct LightGpu {
    vec4 direction_type;    // xyz: direction the light travels (directional, spot); w: type
    vec4 position_cos;      // xyz: position (point, spot); w: cos of the spot's half angle
    vec4 radiance_shadows;  // xyz: radiance (irradiance for directional); w: 1 = casts shadows
};

struct FrameGpu {
    mat4 view_proj;
    mat4 view;
    mat4 inv_view_proj;
    vec4 eye_focal;         // xyz: camera position; w: focal length in pixels
    uvec4 screen;           // x, y: resolution; z: atlas capacity in tiles; w: model count
    uvec4 lights;           // x: light count; y: mesh triangle count; z: `shaded`'s format (SHADED_*)
    vec4 environment;       // xyz: uniform environment radiance (background)
    LightGpu light[MAX_LIGHTS];
    mat4 hat_box;           // world -> hat box space, where the exclusion box is [-1, 1]^3
    vec4 hat_sphere;        // xyz: centre of the preserving sphere (world), w: radius
    uvec4 cull;             // x: CULL_* flags, y: sort buckets per row, z: sort buckets per model
};

// One hair model (groom) in the frame (buffer `models`): uploaded by the CPU each frame and
// only read on the GPU. What the GPU works out per model lives in buffers of its own, one per
// producer, so that the pass graph orders their writers and readers by data alone:
// `model_screen` (transform) and `model_atlas` (atlas_alloc).
struct ModelGpu {
    uvec4 vertices;         // x: first vertex (global), y: vertex count, z: light visibility stride (uints per vertex)
    vec4 depth_range;       // x: nearest, y: farthest linear view depth of the model's bounds
    vec4 material0;         // x: fibre radius, y: beta_m, z: beta_n, w: cuticle tilt (radians)
    vec4 material1;         // xyz: sigma_a (per unit radius), w: eta
    vec4 lobe_scale;        // R, TT, TRT
    vec4 shadow;            // x: fibre transmittance t (n crossings keep t^n, pipeline/core/hair_material.h);
                            // y: 1 = dual scattering on, z: its forward density d_f, w: back density d_b
    vec4 bounds_lo;         // xyz: world-space bounds of the groom (volumes, deep opacity maps)
    vec4 bounds_hi;
    vec4 lod;               // x: strand radius scale sqrt(total/kept) (LOD; 0 reads as 1)
    uvec4 draw;             // x: vertex stride, 1 or 2 = every other vertex (LOD; 0 reads as 1)
    uvec4 render;           // x: the model's first slot in the drawn-vertex buffers (clip_vertices,
                            // shaded, vertex_list, cull_list, segment_bucket, raster_list): they hold
                            // the drawn prefixes of all models back to back, sized to the LOD's cap
};

// Where atlas_alloc placed one model in the visibility atlas (buffer `model_atlas`, per slot).
struct ModelAtlasGpu {
    uvec4 tile_rect;        // x0, y0, nx, ny in tiles of the model's (possibly downscaled) space
    uvec4 atlas;            // x: first atlas tile, y: downscale shift, z: 1 if the model is drawn,
                            // w: tiles it needs at full resolution (0: nothing on screen)
};

// Buffer `model_screen`: per slot, the pixel bounds of the model's vertices (ivec4: min x,
// min y, max x, max y), reset by the CPU each frame (an empty box) and grown by transform.

// Per model state of the cull pass (buffer `cull_state`, after CULL_HEADER_UINTS of
// header: uvec4 cull_globals, x: atlas downscale bound, y: debug count of visibility-bit
// atomics).
SL_CONST uint CULL_HEADER_UINTS = 4;
struct CullModelGpu {
    uvec4 args;             // xyz: indirect dispatch of the rasterizer (64 lanes), w: visible segments
    ivec4 bounds;           // pixel bounds of the visible segments' vertices (min x, min y, max x, max y)
};

// Cached transformed vertex (buffer `clip_vertices`, shared/drawn_vertex.h): fixed-point
// screen position, 16-bit depth renormalized to the model's depth range, projected radius.

SL_NAMESPACE_END
#include "shared/drawn_vertex.h"
#endif
