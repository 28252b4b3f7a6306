#version 460
// raster: the software conservative rasterizer (the talk, "Rasterization"). One lane per
// segment; the two nested pixel loops are flattened into one so lanes of different
// inclination and thickness stay in step. Each fragment passes the full-precision depth
// test against the meshes, adds its coverage, and is inserted into the 3 depth-ordered
// payload layers with 32-bit atomics; fragments behind the last layer skip the insertion
// (early reject with a plain load, as shipped).
// With culling on, the segments come from the cull pass's compacted (and bucket-sorted)
// list through an indirect dispatch, and each workgroup sorts its segments along a Morton
// curve in shared memory first, so that neighbouring lanes write neighbouring pixels.
// NAIVE and CAPTURE are the benchmark's variants (`strandlab bench raster`).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/raster_math.h"
#include "shared/atlas.glsl"
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint FROM_LIST = 0;  // 1: segments from `raster_list`, count in cull_state
layout(constant_id = 1) const uint MORTON = 0;     // 1: Morton sort inside the workgroup (needs FROM_LIST)
layout(constant_id = 2) const uint NAIVE = 0;      // 1: the 2D loop of the talk's first version
layout(constant_id = 3) const uint CAPTURE = 0;    // 1: record each fragment's atomic target; 2: record the lane order

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer Clip { ClipVertex clip[]; };
layout(std430, binding = 3) readonly buffer Flags { uint vertex_flags[]; };
layout(std430, binding = 4) readonly buffer Depth { float mesh_depth[]; };
layout(std430, binding = 5) buffer Atlas { uint atlas[]; };  // layers 0..2, then coverage
layout(std430, binding = 6) readonly buffer CullState { uvec4 cull_globals; CullModelGpu cull[]; };
layout(std430, binding = 7) readonly buffer List { uint raster_list[]; };
layout(std430, binding = 8) buffer Capture { uvec4 capture_header; uvec2 capture[]; };  // x: count, y: capacity
layout(push_constant) uniform Push { uint model; uint atlas_pixels; } pc;

const uint NO_SEGMENT = 0xFFFFFFFFu;
shared uint s_key[64];
shared uint s_seg[64];

uint spread_bits(uint x) {  // 16 bits -> even bits of 32
    x &= 0xFFFFu;
    x = (x | (x << 8)) & 0x00FF00FFu;
    x = (x | (x << 4)) & 0x0F0F0F0Fu;
    x = (x | (x << 2)) & 0x33333333u;
    x = (x | (x << 1)) & 0x55555555u;
    return x;
}

uint span_of(ModelGpu m, uint v) {
    uint stride = max(m.draw.x, 1u), f0 = vertex_flags[v];
    return segment_span(stride, f0, (stride > 1u && (f0 & VERTEX_HAS_NEXT) != 0u) ? vertex_flags[v + 1u] : 0u);
}

void fragment(ModelGpu m, uint seg, ivec2 a, ivec2 b, uint da, uint db, int r, int64_t len, uint shift, int x, int y) {
    PixelSample s = segment_pixel(a, b, da, db, r, len, x, y);
    if (!s.hit) return;
    ivec2 full = ivec2(x, y) << shift;  // the full-resolution pixel for the depth test
    if (depth16_to_view(s.depth16, m.depth_range) >= mesh_depth[full.y * frame.screen.x + full.x]) return;
    uint p = atlas_pixel(m, uvec2(x, y));
    uint payload = make_payload(s.depth16, seg);
    if (CAPTURE == 1u) {
        uint i = atomicAdd(capture_header.x, 1u);
        if (i < capture_header.y) capture[i] = uvec2(p, payload);
    }
    atomicAdd(atlas[3u * pc.atlas_pixels + p], uint(s.coverage * float(COVERAGE_SCALE) + 0.5));
    if (payload >= atlas[2u * pc.atlas_pixels + p]) return;  // early reject (plain load)
    for (uint layer = 0u; layer < ATLAS_LAYERS; ++layer) {
        uint old = atomicMin(atlas[layer * pc.atlas_pixels + p], payload);
        if (old == PAYLOAD_EMPTY) break;
        payload = max(old, payload);
    }
}

void main() {
    ModelGpu m = models[pc.model];
    if (m.atlas.z == 0u) return;  // uniform over the dispatch
    uint lane = gl_LocalInvocationID.x, gid = gl_GlobalInvocationID.x;
    uint seg = NO_SEGMENT;
    if (FROM_LIST == 1u) {
        if (gid < cull[pc.model].args.w) seg = raster_list[m.vertices.x + gid];
    } else if (gid < m.vertices.y) {
        seg = gid;
    }
    if (MORTON == 1u) {
        // Key: the Morton code of the segment's midpoint pixel; empty lanes sort last.
        uint key = 0xFFFFFFFFu;
        if (seg != NO_SEGMENT) {
            uint v = m.vertices.x + seg, span = span_of(m, v);
            ivec2 mid = clamp((clip[v].data.xy + clip[v + max(span, 1u)].data.xy) >> (SUBPIXEL_BITS + 1), ivec2(0),
                              ivec2(0xFFFF));
            key = spread_bits(uint(mid.x)) | (spread_bits(uint(mid.y)) << 1);
        }
        s_key[lane] = key;
        s_seg[lane] = seg;
        // Bitonic sort of the 64 (key, segment) pairs.
        for (uint k = 2u; k <= 64u; k <<= 1)
            for (uint j = k >> 1; j > 0u; j >>= 1) {
                barrier();
                uint o = lane ^ j;
                if (o > lane) {
                    uint ka = s_key[lane], kb = s_key[o], sa = s_seg[lane], sb = s_seg[o];
                    bool greater = ka > kb || (ka == kb && sa > sb);
                    if (greater == ((lane & k) == 0u)) {
                        s_key[lane] = kb; s_key[o] = ka;
                        s_seg[lane] = sb; s_seg[o] = sa;
                    }
                }
            }
        barrier();
        seg = s_seg[lane];
        if (CAPTURE == 2u && gid < capture_header.y) capture[gid] = uvec2(s_key[lane], seg);
    } else if (CAPTURE == 2u && gid < capture_header.y) {
        capture[gid] = uvec2(0u, seg);
    }
    if (seg == NO_SEGMENT) return;
    uint v = m.vertices.x + seg, span = span_of(m, v);
    if (span == 0u) return;
    ivec4 c0 = clip[v].data, c1 = clip[v + span].data;
    if (((c0.z >> 16) & 1) == 0 || ((c1.z >> 16) & 1) == 0) return;
    uint shift = m.atlas.y;
    ivec2 a = c0.xy >> shift, b = c1.xy >> shift;
    int r = segment_half_width(c0.w, c1.w, shift);
    uint da = uint(c0.z) & 0xFFFFu, db = uint(c1.z) & 0xFFFFu;
    const int one = 1 << SUBPIXEL_BITS;
    // The trapezoid's pixel bounds, clipped to the model's tiles and to the screen.
    ivec2 rect_lo = ivec2(m.tile_rect.xy * ATLAS_TILE), rect_hi = ivec2((m.tile_rect.xy + m.tile_rect.zw) * ATLAS_TILE) - 1;
    rect_hi = min(rect_hi, (ivec2(frame.screen.xy) - 1) >> shift);
    int pad = (r >> (8 - SUBPIXEL_BITS)) + one;
    ivec2 lo = max((min(a, b) - pad) >> SUBPIXEL_BITS, rect_lo);
    ivec2 hi = min((max(a, b) + pad) >> SUBPIXEL_BITS, rect_hi);
    if (hi.x < lo.x || hi.y < lo.y) return;
    int64_t len = isqrt64(int64_t(b.x - a.x) * int64_t(b.x - a.x) + int64_t(b.y - a.y) * int64_t(b.y - a.y));
    if (NAIVE == 1u) {
        for (int x = lo.x; x <= hi.x; ++x)
            for (int y = lo.y; y <= hi.y; ++y) fragment(m, seg, a, b, da, db, r, len, shift, x, y);
        return;
    }
    int h = hi.y - lo.y + 1;
    int n = (hi.x - lo.x + 1) * h;
    // Flattened loop: column by column, top to bottom.
    for (int k = 0; k < n; ++k) fragment(m, seg, a, b, da, db, r, len, shift, lo.x + k / h, lo.y + k % h);
}
