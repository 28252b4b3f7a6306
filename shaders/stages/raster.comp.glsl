#version 460
// raster: the software conservative rasterizer (the talk, "Rasterization"). One lane per
// segment; the two nested pixel loops are flattened into one so lanes of different
// inclination and thickness stay in step. Each fragment passes the full-precision depth
// test against the meshes, adds its coverage, and is inserted into the 3 depth-ordered
// payload layers with 32-bit atomics; fragments behind the last layer skip the insertion
// (early reject with a plain load, as shipped).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/raster_math.h"
#include "shared/atlas.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer Clip { ClipVertex clip[]; };
layout(std430, binding = 3) readonly buffer Flags { uint vertex_flags[]; };
layout(std430, binding = 4) readonly buffer Depth { float mesh_depth[]; };
layout(std430, binding = 5) buffer Atlas { uint atlas[]; };  // layers 0..2, then coverage
layout(push_constant) uniform Push { uint model; uint atlas_pixels; } pc;

void main() {
    ModelGpu m = models[pc.model];
    uint seg = gl_GlobalInvocationID.x;
    if (m.atlas.z == 0u || seg >= m.vertices.y) return;
    uint v = m.vertices.x + seg;
    if ((vertex_flags[v] & VERTEX_HAS_NEXT) == 0u) return;
    ivec4 c0 = clip[v].data, c1 = clip[v + 1].data;
    if (((c0.z >> 16) & 1) == 0 || ((c1.z >> 16) & 1) == 0) return;
    uint shift = m.atlas.y;
    ivec2 a = c0.xy >> shift, b = c1.xy >> shift;
    int r = segment_half_width(c0.w, c1.w, shift);
    uint da = uint(c0.z) & 0xFFFFu, db = uint(c1.z) & 0xFFFFu;
    const int one = 1 << SUBPIXEL_BITS;
    // The trapezoid's pixel bounds, clipped to the model's tiles.
    ivec2 rect_lo = ivec2(m.tile_rect.xy * ATLAS_TILE), rect_hi = ivec2((m.tile_rect.xy + m.tile_rect.zw) * ATLAS_TILE) - 1;
    int pad = (r >> (8 - SUBPIXEL_BITS)) + one;
    ivec2 lo = max((min(a, b) - pad) >> SUBPIXEL_BITS, rect_lo);
    ivec2 hi = min((max(a, b) + pad) >> SUBPIXEL_BITS, rect_hi);
    if (hi.x < lo.x || hi.y < lo.y) return;
    int64_t len = isqrt64(int64_t(b.x - a.x) * int64_t(b.x - a.x) + int64_t(b.y - a.y) * int64_t(b.y - a.y));
    int h = hi.y - lo.y + 1;
    int n = (hi.x - lo.x + 1) * h;
    // Flattened loop: column by column, top to bottom.
    for (int k = 0; k < n; ++k) {
        int x = lo.x + k / h, y = lo.y + k % h;
        PixelSample s = segment_pixel(a, b, da, db, r, len, x, y);
        if (!s.hit) continue;
        ivec2 full = ivec2(x, y) << shift;  // the full-resolution pixel for the depth test
        if (depth16_to_view(s.depth16, m.depth_range) >= mesh_depth[full.y * frame.screen.x + full.x]) continue;
        uint p = atlas_pixel(m, uvec2(x, y));
        atomicAdd(atlas[3u * pc.atlas_pixels + p], uint(s.coverage * float(COVERAGE_SCALE) + 0.5));
        uint payload = make_payload(s.depth16, seg);
        if (payload >= atlas[2u * pc.atlas_pixels + p]) continue;  // early reject (plain load)
        for (uint layer = 0u; layer < ATLAS_LAYERS; ++layer) {
            uint old = atomicMin(atlas[layer * pc.atlas_pixels + p], payload);
            if (old == PAYLOAD_EMPTY) break;
            payload = max(old, payload);
        }
    }
}
