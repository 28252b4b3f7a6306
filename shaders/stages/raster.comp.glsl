#version 460
// raster: the software conservative rasterizer (the talk, "Rasterization"). One lane per
// segment; the two nested pixel loops are flattened into one so lanes of different
// inclination and thickness stay in step. Each fragment passes the full-precision depth
// test against the meshes, adds its coverage, and is inserted into the 3 depth-ordered
// payload layers with 32-bit atomics; fragments behind the last layer skip the insertion
// (early reject with a plain load, as shipped).
// With culling on, the segments come from the cull pass's compacted (and bucket-sorted)
// list through an indirect dispatch; the MORTON variants sort each workgroup's or subgroup's
// segments along a Morton curve first, so that neighbouring lanes write neighbouring pixels
// (slower than the bucket order alone on an H200: pipeline/stages/raster.h).
// The benchmark's variants (`strandlab bench raster`), all writing the same atlas bits:
// NAIVE (the talk's first 2D loop), CAPTURE (fragment capture for the speed of light),
// RULE32 (the per-fragment rule in 32-bit incremental arithmetic, shared/raster_rule32.h)
// and STACK (the talk's pixel-request stacks in shared memory: lanes push their hits, and the
// workgroup, or each subgroup, drains them with every lane busy, once for the depth tests and
// once for the atomic writes).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_vote : require
#extension GL_KHR_shader_subgroup_shuffle : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "shared/raster_math.h"
#include "shared/raster_rule32.h"
#include "shared/atlas.glsl"
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint FROM_LIST = 0;  // 1: segments from `raster_list`, count in cull_state
layout(constant_id = 1) const uint MORTON = 0;     // Morton sort (needs FROM_LIST): 1 inside the workgroup,
                                                   // 2 inside each subgroup (shuffles, no barrier)
layout(constant_id = 2) const uint NAIVE = 0;      // 1: the 2D loop of the talk's first version
layout(constant_id = 3) const uint CAPTURE = 0;    // 1: record each fragment's atomic target; 2: record the lane order;
                                                   // the benchmark's diagnostics, writing no atlas: 3 every pixel
                                                   // test without the fragments' loads and atomics, 4 the setup alone
layout(constant_id = 4) const uint RULE32 = 0;     // 1: the 32-bit incremental rule (0: segment_pixel per fragment)
layout(constant_id = 5) const uint STACK = 0;      // pixel-request stacks (flattened loop; NAIVE ignored):
                                                   // 1: one per workgroup, 2: one per subgroup (the talk's)
layout(constant_id = 6) const uint PIPELINE = 1;   // the loops' hits in flight at each stage: 1 (shipped) or 2
layout(constant_id = 7) const uint COLUMN_EXIT = 0;  // 1: the flattened loop (RULE32) leaves a column at its
                                                    // first miss after a hit; 2: and starts the next column
                                                    // below the rows it cannot hit; 3: steps each column's
                                                    // exact run of hits only (span_loop)

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer ClipVertices { ClipVertex clip[]; };
layout(std430, binding = 3) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 4) readonly buffer MeshDepth { float mesh_depth[]; };
layout(std430, binding = 5) buffer Atlas { uint atlas[]; };  // layers 0..2, then coverage
layout(std430, binding = 6) readonly buffer CullState { CULL_STATE_MEMBERS; };
layout(std430, binding = 7) readonly buffer RasterList { uint raster_list[]; };
layout(std430, binding = 9) readonly buffer ModelAtlas { ModelAtlasGpu model_atlas[]; };
layout(std430, binding = 8) buffer RasterCapture { uvec4 capture_header; uvec2 capture[]; };  // x: count, y: capacity
layout(push_constant) uniform Push { RasterPush pc; };

const uint NO_SEGMENT = 0xFFFFFFFFu;
const uint GROUP = gl_WorkGroupSize.x;
shared uint s_key[64];
shared uint s_seg[64];

// Each round pushes at most one request per lane and drains a full group (workgroup or
// subgroup) when one is there, so fewer than twice the group's lanes are ever outstanding.
const uint STACK_CAP = STACK != 0u && COLUMN_EXIT != 3u ? 2u * GROUP : 1u;
shared uvec4 s_depth_req[STACK_CAP];  // x: mesh depth index, y: atlas pixel, z: payload, w: depth16 | coverage << 16
shared uvec4 s_write_req[STACK_CAP];  // x: atlas pixel, y: payload, z: coverage
shared uint s_depth_tail, s_write_tail, s_done;
// STACK 2 over the exact column spans: each subgroup's ring of 2 x its lanes of deferred hits
// (a power of two, so a position is a mask). Fewer than a subgroup are ever deferred
// (span_stack_loop), so a round's pushes never reach the slots an earlier round popped.
const uint SPAN_RING = STACK == 2u && COLUMN_EXIT == 3u ? 2u * GROUP : 1u;
shared uint s_ring_pix[SPAN_RING];      // x | y << 16
shared uint s_ring_payload[SPAN_RING];
shared uint s_ring_dc[SPAN_RING];       // depth16 | coverage << 16

// The lane's segment and where its pixel loop stands.
ModelGpu g_m;
ModelAtlasGpu g_place;  // the model's space in the atlas
uint g_seg, g_shift, g_da, g_db;
ivec2 g_a, g_b, g_lo;
int g_r;
int64_t g_len;
int g_w, g_h, g_n, g_k;  // pixel k of the n = w * h of the box, column by column (columns of h)
int g_i, g_j;            // RULE32: column and row of pixel k
Rule32 g_rule;           // RULE32: the segment's setup
Edge32 g_col, g_cur;     // RULE32: the edge values at the top of column i and at pixel k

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

uint mesh_index(ivec2 pix) {  // the full-resolution pixel for the depth test
    ivec2 full = pix << g_shift;
    return uint(full.y) * frame.screen.x + uint(full.x);
}

bool nearer(uint depth16, float mesh) { return depth16_to_view(depth16, g_m.depth_range) < mesh; }
bool in_front(uint depth16, uint mesh) { return nearer(depth16, mesh_depth[mesh]); }

uint coverage_fixed(float c) { return uint(c * float(COVERAGE_SCALE) + 0.5); }

// Coverage add and insertion into the depth-ordered layers, in two parts: begin_insert's
// layer-0 atomic returns a value that finish_insert waits on, so the loops can issue other
// work in between. `back` is layer 2 as read at any earlier time: the layers only decrease,
// so a stale value rejects fewer fragments, and the insertion of a fragment behind all three
// layers changes nothing (the same atlas).
struct Insertion { bool on; uint p; uint payload; uint old; };  // old: layer 0 before its atomicMin
const Insertion NO_INSERTION = Insertion(false, 0u, 0u, 0u);
Insertion begin_insert(uint p, uint payload, uint cov, uint back) {
    if (CAPTURE == 1u) {
        uint i = atomicAdd(capture_header.x, 1u);
        if (i < capture_header.y) capture[i] = uvec2(p, payload);
    }
    atomicAdd(atlas[3u * pc.atlas_pixels + p], cov);
    if (payload >= back) return NO_INSERTION;  // early reject (the plain load `back`)
    return Insertion(true, p, payload, atomicMin(atlas[p], payload));
}
void finish_insert(Insertion ins) {
    if (!ins.on || ins.old == PAYLOAD_EMPTY) return;
    uint payload = max(ins.old, ins.payload);
    for (uint layer = 1u; layer < ATLAS_LAYERS; ++layer) {
        uint old = atomicMin(atlas[layer * pc.atlas_pixels + ins.p], payload);
        if (old == PAYLOAD_EMPTY) break;
        payload = max(old, payload);
    }
}
void write_fragment(uint p, uint payload, uint cov) {
    finish_insert(begin_insert(p, payload, cov, atlas[2u * pc.atlas_pixels + p]));
}

// The loops' fragments are pipelined, three hits deep: when a lane finds hit N + 1 it issues
// that hit's two loads (the mesh depth, layer 2 for the early reject), then hit N's depth test,
// coverage add and layer-0 atomic, and only then waits on hit N - 1's layer-0 result to finish
// its insertion. A lane's hits were serial, each waiting for two loads and an atomic. Each
// lane's segment covers a pixel once, so reordering its hits' atomics leaves the atlas the same.
// PIPELINE 2 (a benchmark variant, not yet timed on a GPU) keeps two hits at each stage, so a
// hit's loads are used and its layer-0 result waited on two hits after they were issued;
// g_pend2 and g_ins2 are the older of each stage's two.
struct Pending { bool on; uint p; uint payload; uint cov; uint depth16; float mesh; uint back; };
const Pending NO_PENDING = Pending(false, 0u, 0u, 0u, 0u, 0.0, 0u);
Pending g_pend, g_pend2;
Insertion g_ins, g_ins2;

// A pending hit's depth test and, when it passes, the start of its insertion.
Insertion start_insert(Pending h) {
    if (!h.on || !nearer(h.depth16, h.mesh)) return NO_INSERTION;
    return begin_insert(h.p, h.payload, h.cov, h.back);
}

// The pipeline's step: `next`'s loads are in flight; the oldest pending hit starts its
// insertion, and the oldest insertion finishes.
void advance_fragments(Pending next) {
    if (PIPELINE == 2u) {
        Insertion ins = start_insert(g_pend2);
        finish_insert(g_ins2);
        g_ins2 = g_ins;
        g_ins = ins;
        g_pend2 = g_pend;
    } else {
        Insertion ins = start_insert(g_pend);
        finish_insert(g_ins);
        g_ins = ins;
    }
    g_pend = next;
}

uint g_dry;  // CAPTURE 3 and 4: a checksum of the work done, which keeps the compiler from dropping it

void fragment(ivec2 pix, PixelSample s) {
    if (!s.hit) return;
    if (CAPTURE == 3u) {
        g_dry += make_payload(s.depth16, g_seg) ^ coverage_fixed(s.coverage) ^ uint(pix.x + (pix.y << 16));
        return;
    }
    uint p = atlas_pixel(g_place, uvec2(pix));
    advance_fragments(Pending(true, p, make_payload(s.depth16, g_seg), coverage_fixed(s.coverage), s.depth16,
                              mesh_depth[mesh_index(pix)], atlas[2u * pc.atlas_pixels + p]));
}

// After the loops: the pending hits' atomics, then every insertion's end.
void drain_fragments() {
    for (uint d = 0u; d < PIPELINE; ++d) advance_fragments(NO_PENDING);
    if (PIPELINE == 2u) finish_insert(g_ins2);
    finish_insert(g_ins);
}

// Sets up the lane's segment; g_n stays 0 when it draws nothing.
void setup_segment(uint seg) {
    uint v = g_m.vertices.x + seg, span = span_of(g_m, v), r = g_m.render.x + seg;
    if (span == 0u) return;
    ivec4 c0 = clip_data(clip[r]), c1 = clip_data(clip[r + span]);
    if (((c0.z >> 16) & 1) == 0 || ((c1.z >> 16) & 1) == 0) return;
    g_seg = seg;
    g_shift = g_place.atlas.y;
    g_a = c0.xy >> g_shift;
    g_b = c1.xy >> g_shift;
    g_r = segment_half_width(c0.w, c1.w, g_shift);
    g_da = uint(c0.z) & 0xFFFFu;
    g_db = uint(c1.z) & 0xFFFFu;
    // The trapezoid's pixel bounds (raster_box), clipped to the model's tiles and to the screen.
    ivec2 rect_lo = ivec2(g_place.tile_rect.xy * ATLAS_TILE), rect_hi = ivec2((g_place.tile_rect.xy + g_place.tile_rect.zw) * ATLAS_TILE) - 1;
    rect_hi = min(rect_hi, (ivec2(frame.screen.xy) - 1) >> g_shift);
    int rule_shift = RULE32 == 1u ? rule32_shift(g_a, g_b, g_r) : 0;  // not the atlas's g_shift
    PixelBox box = raster_box(g_a, g_b, g_r, rule_shift > 0);
    ivec2 lo = max(box.lo, rect_lo);
    ivec2 hi = min(box.hi, rect_hi);
    if (hi.x < lo.x || hi.y < lo.y) return;
    g_lo = lo;
    g_w = hi.x - lo.x + 1;
    g_h = hi.y - lo.y + 1;
    g_n = g_w * g_h;
    g_k = 0;
    if (RULE32 == 1u) {
        g_rule = rule32_setup(g_a, g_b, g_da, g_db, g_r, rule_shift);
        g_col = rule32_at(g_rule, g_a, lo.x, lo.y);
        g_cur = g_col;
        g_i = 0;
        g_j = 0;
    } else {
        g_len = isqrt64(int64_t(g_b.x - g_a.x) * int64_t(g_b.x - g_a.x) + int64_t(g_b.y - g_a.y) * int64_t(g_b.y - g_a.y));
    }
}

// The flattened loop's cursor: pixel k, its sample, the step to pixel k + 1.
ivec2 cursor_pixel() { return RULE32 == 1u ? g_lo + ivec2(g_i, g_j) : g_lo + ivec2(g_k / g_h, g_k % g_h); }

PixelSample cursor_sample(ivec2 pix) {
    if (RULE32 == 1u) return rule32_sample(g_rule, g_cur);
    return segment_pixel(g_a, g_b, g_da, g_db, g_r, g_len, pix.x, pix.y);
}

bool g_col_hit;  // COLUMN_EXIT: the current column has had a hit
int g_first;     // COLUMN_EXIT 2: the current column's first hit row (-1 before it)
int g_lead;      // COLUMN_EXIT 2: the least the first hit row can change from a column to the next
                 // (rule32_lead_rows: shared/raster_rule32.h, checked by RasterRule32.LeadRowsNeverSkipAHit)

void cursor_advance() {
    ++g_k;
    if (RULE32 == 0u) return;
    if (++g_j < g_h) {
        g_cur = rule32_step_y(g_rule, g_cur);
    } else {
        g_j = 0;
        ++g_i;
        g_col = rule32_step_x(g_rule, g_col);
        g_cur = g_col;
        g_col_hit = false;
        if (COLUMN_EXIT == 2u) {  // the rows above the next column's first possible hit, stepped over untested
            int j0 = rule32_lead_start(g_first, g_lead, g_h);
            for (int r = 0; r < j0; ++r) g_cur = rule32_step_y(g_rule, g_cur);
            g_j = j0;
            g_k += j0;
            g_first = -1;
        }
    }
}

// The talk's first version: two nested loops, column by column.
// (Ending a column at its first miss after a hit, as the 32-bit rule's one run of hits a column
// allows, was slower on an H100: hero 0.830 against 0.787 ms, results/perf/h100-2026-12-24b/.)
void naive_loop() {
    for (int i = 0; i < g_w; ++i) {
        if (RULE32 == 1u) g_cur = g_col;
        for (int j = 0; j < g_h; ++j) {
            ivec2 pix = g_lo + ivec2(i, j);
            fragment(pix, cursor_sample(pix));
            if (RULE32 == 1u) g_cur = rule32_step_y(g_rule, g_cur);
        }
        if (RULE32 == 1u) g_col = rule32_step_x(g_rule, g_col);
    }
}

// With COLUMN_EXIT a lane leaves a column at its first miss after a hit: a column's hits are
// one run (rule32_sample's two conditions are intervals of the row), so the rest are misses.
// Unlike the naive loop's exit (slower: a warp waits for its longest column anyway), a lane of
// the flattened loop goes on to its next column at once.
void flattened_loop() {
    g_col_hit = false;
    g_first = -1;
    if (COLUMN_EXIT == 2u) g_lead = rule32_lead_rows(g_rule);
    for (; g_k < g_n; cursor_advance()) {
        ivec2 pix = cursor_pixel();
        PixelSample s = cursor_sample(pix);
        if (COLUMN_EXIT != 0u) {
            if (!s.hit && g_col_hit) {  // to the column's last row: cursor_advance starts the next
                g_k += g_h - 1 - g_j;
                g_j = g_h - 1;
                continue;
            }
            if (COLUMN_EXIT == 2u && s.hit && !g_col_hit) g_first = g_j;
            g_col_hit = g_col_hit || s.hit;
        }
        fragment(pix, s);
    }
}

// COLUMN_EXIT 3: each column's hits are the rows [first, last] that rule32_span_rows gives
// (shared/raster_rule32.h, exact: RasterRule32.SpanRowsAreExactlyEachColumnsHits), stepped by
// division-free quotient-remainder bounds from column to column; a lane steps its hits only,
// one step for a column without, the rows above a column's first hit stepped over untested.
// The current column's run of hits, g_cur at its first (or at the top, for a column without).
ivec2 span_start(Spans32 sp) {
    ivec2 rows = rule32_span_rows(sp, g_rule, g_col, g_h);
    g_cur = g_col;
    if (rows.x <= rows.y)  // else rows.x may lie far below the box
        for (int r = 0; r < rows.x; ++r) g_cur = rule32_step_y(g_rule, g_cur);
    return rows;
}

// The span loop's cursor: column g_si, row g_sj of its run g_rows.
Spans32 g_sp;
ivec2 g_rows;
int g_si, g_sj;
void span_begin() {
    g_sp = rule32_spans(g_rule, g_col);
    g_rows = span_start(g_sp);
    g_si = 0;
    g_sj = g_rows.x;
}
void span_advance() {  // to the run's next row, else the next column's first
    if (g_sj < g_rows.y) {
        ++g_sj;
        g_cur = rule32_step_y(g_rule, g_cur);
    } else {
        ++g_si;
        g_col = rule32_step_x(g_rule, g_col);
        g_sp = rule32_spans_step(g_sp);
        g_rows = span_start(g_sp);
        g_sj = g_rows.x;
    }
}

void span_loop() {
    span_begin();
    while (g_si < g_w) {
        if (g_sj <= g_rows.y) fragment(g_lo + ivec2(g_si, g_sj), rule32_sample(g_rule, g_cur));
        span_advance();
    }
}

// Pixel-request stacks. Each round, every lane with pixels left rasterizes until it has one
// hit and pushes it (cheap, divergent work); then, when a full workgroup of requests is there
// (or every lane is done), all lanes pop one each for the depth test (the passing ones are
// pushed to the second stack), and likewise for the atomic writes. Counters are read only
// between barriers, so every lane sees the same heads and the loop stays uniform.
void stack_loop() {
    uint lane = gl_LocalInvocationID.x;
    if (lane == 0u) {
        s_depth_tail = 0u;
        s_write_tail = 0u;
        s_done = 0u;
    }
    barrier();
    uint depth_head = 0u, write_head = 0u;
    bool done = false;
    for (;;) {
        if (!done) {
            bool pushed = false;
            while (!pushed && g_k < g_n) {
                ivec2 pix = cursor_pixel();
                PixelSample s = cursor_sample(pix);
                cursor_advance();
                if (s.hit) {
                    uint slot = atomicAdd(s_depth_tail, 1u) % STACK_CAP;
                    s_depth_req[slot] = uvec4(mesh_index(pix), atlas_pixel(g_place, uvec2(pix)), make_payload(s.depth16, g_seg),
                                              s.depth16 | (coverage_fixed(s.coverage) << 16));
                    pushed = true;
                }
            }
            if (g_k >= g_n) {
                done = true;
                atomicAdd(s_done, 1u);
            }
        }
        barrier();
        bool all_done = s_done == GROUP;
        uint n = s_depth_tail - depth_head;
        uint take = (n >= GROUP || all_done) ? min(n, GROUP) : 0u;
        if (lane < take) {
            uvec4 q = s_depth_req[(depth_head + lane) % STACK_CAP];
            if (in_front(q.w & 0xFFFFu, q.x)) s_write_req[atomicAdd(s_write_tail, 1u) % STACK_CAP] = uvec4(q.y, q.z, q.w >> 16, 0u);
        }
        depth_head += take;
        barrier();
        uint m = s_write_tail - write_head;
        uint wtake = (m >= GROUP || all_done) ? min(m, GROUP) : 0u;
        if (lane < wtake) {
            uvec4 w = s_write_req[(write_head + lane) % STACK_CAP];
            write_fragment(w.x, w.y, w.z);
        }
        write_head += wtake;
        if (all_done && take == n && wtake == m) break;
    }
}

// The talk's version: each subgroup owns 2 x its lanes of the stacks and pushes with ballots,
// so only subgroup barriers are needed (no workgroup barrier). Each round every lane with
// pixels left tests one pixel, in step as in the flattened loop, and pushes it if it hits;
// the depth tests and the atomic writes (the memory traffic) run only on full subgroups of
// requests. (Testing until a hit, as the workgroup stacks do, lets one lane's empty pixels
// hold up the subgroup's round: 1.68x the flattened loop on the H100, h100-2026-12-23c. One
// pixel a round is 0.77x that on an H200 with the 64-bit rule, 1.10x with the 32-bit rule,
// and still slower than the naive loop: results/perf/h200-2026-12-24b/.)
// Entries are popped from the top; the counts are subgroup-uniform registers.
void subgroup_stack_loop() {
    uint sg = gl_SubgroupSize, lane = gl_SubgroupInvocationID, base = gl_SubgroupID * 2u * sg;
    uint depth_n = 0u, write_n = 0u;
    for (;;) {
        bool has = false;
        ivec2 pix;
        PixelSample s;
        if (g_k < g_n) {
            pix = cursor_pixel();
            s = cursor_sample(pix);
            cursor_advance();
            has = s.hit;
        }
        bool all_done = subgroupAll(g_k >= g_n);
        uvec4 ballot = subgroupBallot(has);
        if (has)
            s_depth_req[base + depth_n + subgroupBallotExclusiveBitCount(ballot)] =
                uvec4(mesh_index(pix), atlas_pixel(g_place, uvec2(pix)), make_payload(s.depth16, g_seg),
                      s.depth16 | (coverage_fixed(s.coverage) << 16));
        depth_n += subgroupBallotBitCount(ballot);
        subgroupMemoryBarrierShared();
        subgroupBarrier();
        uint take = (depth_n >= sg || all_done) ? min(depth_n, sg) : 0u;
        bool pass = false;
        uvec4 q = uvec4(0u);
        if (lane < take) {
            q = s_depth_req[base + depth_n - take + lane];
            pass = in_front(q.w & 0xFFFFu, q.x);
        }
        depth_n -= take;
        ballot = subgroupBallot(pass);
        if (pass) s_write_req[base + write_n + subgroupBallotExclusiveBitCount(ballot)] = uvec4(q.y, q.z, q.w >> 16, 0u);
        write_n += subgroupBallotBitCount(ballot);
        subgroupMemoryBarrierShared();
        subgroupBarrier();
        uint wtake = (write_n >= sg || all_done) ? min(write_n, sg) : 0u;
        if (lane < wtake) {
            uvec4 w = s_write_req[base + write_n - wtake + lane];
            write_fragment(w.x, w.y, w.z);
        }
        write_n -= wtake;
        if (all_done && depth_n == 0u && write_n == 0u) break;
        subgroupBarrier();  // the pops are read before the next round pushes over them
    }
}

// The talk's request stack over the exact column spans (STACK 2, COLUMN_EXIT 3). Each round,
// every lane with hits left takes one step of span_loop. When the round's hits and the deferred
// ones fill the subgroup, every lane issues a hit's loads, depth test and atomics through the
// loops' one-hit-deep pipeline (advance_fragments): its own, or one popped from the ring if it has
// none, so the memory traffic runs on full subgroups. Otherwise the round's hits are pushed and
// wait. A round where every lane hits touches no shared memory at all; at the end the deferred
// hits drain. One stack, not the talk's two (depth tests, then writes): about 86 % of hero's hits
// pass the depth test (12.33M fragments of 14.3M hits, results/perf/h200-2026-12-25f/targets/
// bench-hero.txt), so a second stack would compact little.
Pending pending_hit(ivec2 pix, uint payload, uint depth16, uint cov) {
    uint p = atlas_pixel(g_place, uvec2(pix));
    return Pending(true, p, payload, cov, depth16, mesh_depth[mesh_index(pix)], atlas[2u * pc.atlas_pixels + p]);
}

void span_stack_loop() {
    uint sg = gl_SubgroupSize, lane = gl_SubgroupInvocationID, mask = 2u * sg - 1u, base = gl_SubgroupID * 2u * sg;
    uint head = 0u, tail = 0u;  // subgroup-uniform positions in the ring; tail - head < sg
    bool left = g_n > 0;
    if (left) span_begin();
    for (;;) {
        bool has = false;
        ivec2 pix = ivec2(0);
        PixelSample s;
        if (left) {
            if (g_sj <= g_rows.y) {
                pix = g_lo + ivec2(g_si, g_sj);
                s = rule32_sample(g_rule, g_cur);
                has = s.hit;
            }
            span_advance();
            left = g_si < g_w;
        }
        bool all_done = subgroupAll(!left);  // no hits after this round's
        uvec4 ballot = subgroupBallot(has);
        uint c = subgroupBallotBitCount(ballot), n = tail - head;
        if (c + n >= sg || all_done) {
            Pending next = NO_PENDING;
            if (has) {
                next = pending_hit(pix, make_payload(s.depth16, g_seg), s.depth16, coverage_fixed(s.coverage));
            } else {
                uint hole = lane - subgroupBallotExclusiveBitCount(ballot);  // lanes below without a hit
                if (hole < n) {
                    uint slot = base + ((head + hole) & mask), pp = s_ring_pix[slot], dc = s_ring_dc[slot];
                    next = pending_hit(ivec2(pp & 0xFFFFu, pp >> 16), s_ring_payload[slot], dc & 0xFFFFu, dc >> 16);
                }
            }
            head += min(sg - c, n);
            advance_fragments(next);
            if (all_done && head == tail) break;
        } else {
            if (has) {
                uint slot = base + ((tail + subgroupBallotExclusiveBitCount(ballot)) & mask);
                s_ring_pix[slot] = uint(pix.x) | (uint(pix.y) << 16);
                s_ring_payload[slot] = make_payload(s.depth16, g_seg);
                s_ring_dc[slot] = s.depth16 | (coverage_fixed(s.coverage) << 16);
            }
            tail += c;
            subgroupMemoryBarrierShared();  // the pushes are seen by the lanes that pop them
            subgroupBarrier();
        }
    }
    drain_fragments();
}

void main() {
    g_m = models[pc.model];
    g_place = model_atlas[pc.model];
    if (g_place.atlas.z == 0u) return;  // uniform over the dispatch
    uint lane = gl_LocalInvocationID.x, gid = gl_GlobalInvocationID.x;
    uint seg = NO_SEGMENT;
    if (FROM_LIST == 1u) {
        if (gid < cull[pc.model].args.w) seg = raster_list[g_m.render.x + gid];
    } else if (gid < g_m.vertices.y) {
        seg = gid;
    }
    // Key: the Morton code of the segment's midpoint pixel; empty lanes sort last.
    uint key = 0xFFFFFFFFu;
    if (MORTON != 0u && seg != NO_SEGMENT) {
        uint v = g_m.vertices.x + seg, span = span_of(g_m, v), r = g_m.render.x + seg;
        ivec2 mid = clamp((clip_data(clip[r]).xy + clip_data(clip[r + max(span, 1u)]).xy) >> (SUBPIXEL_BITS + 1), ivec2(0),
                          ivec2(0xFFFF));
        key = spread_bits(uint(mid.x)) | (spread_bits(uint(mid.y)) << 1);
    }
    if (MORTON == 2u) {
        // Bitonic sort of the subgroup's (key, segment) pairs through shuffles: log2(n) (log2(n) + 1) / 2
        // exchanges (15 for 32 lanes), no shared memory and no barrier, against the workgroup
        // sort's 21 barriers; neighbours in a subgroup, the lanes that run together, still
        // draw neighbouring pixels.
        uint sl = gl_SubgroupInvocationID;
        for (uint k = 2u; k <= gl_SubgroupSize; k <<= 1)
            for (uint j = k >> 1; j > 0u; j >>= 1) {
                uint ko = subgroupShuffleXor(key, j), so = subgroupShuffleXor(seg, j);
                bool other_less = ko < key || (ko == key && so < seg);
                bool keep_min = ((sl & j) == 0u) == ((sl & k) == 0u);  // the pair's lower lane of an ascending run
                if (keep_min == other_less && (ko != key || so != seg)) {
                    key = ko;
                    seg = so;
                }
            }
        if (CAPTURE == 2u && gid < capture_header.y) capture[gid] = uvec2(key, seg);
    } else if (MORTON == 1u) {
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
    g_n = 0;
    g_k = 0;
    g_dry = 0u;
    g_shift = g_place.atlas.y;  // a stack's lanes pop hits of other lanes' segments
    if (seg != NO_SEGMENT) setup_segment(seg);
    if (CAPTURE == 4u) {
        if (g_n > 0) g_dry = uint(g_n) ^ uint(g_rule.tn_end) ^ uint(g_rule.cr_max) ^ g_col.zq ^ uint(g_rule.zq_x + g_rule.zr_y);
        g_n = 0;
    }
    if (STACK == 1u) {
        stack_loop();  // every lane takes part, with or without a segment
    } else if (STACK == 2u && COLUMN_EXIT == 3u) {
        g_pend = NO_PENDING;
        g_pend2 = NO_PENDING;
        g_ins = NO_INSERTION;
        g_ins2 = NO_INSERTION;
        span_stack_loop();  // every lane of the subgroup takes part
    } else if (STACK == 2u) {
        subgroup_stack_loop();
    } else if (g_n > 0) {
        g_pend = NO_PENDING;
        g_pend2 = NO_PENDING;
        g_ins = NO_INSERTION;
        g_ins2 = NO_INSERTION;
        if (NAIVE == 1u) naive_loop();
        else if (COLUMN_EXIT == 3u) span_loop();
        else flattened_loop();
        drain_fragments();
    }
    if (CAPTURE >= 3u && g_dry == 0x9E3779B9u) atomicAdd(capture_header.z, 1u);  // all but never
}
