#version 460
// cull: coarse per-segment culling before rasterization (the talk, "Culling"): frustum
// (the clip cache), occlusion against the 16x downscaled mesh depth, hat culling (a box
// minus a preserving sphere). A visible segment raises its bit in `segment_visible` (one
// atomicOr per subgroup and word), is appended to the model's compacted list (one atomic
// per subgroup), counted into its screen bucket for the counting sort, and extends the
// model's real screen bounds (one atomic per subgroup per side).
// Every test is conservative with respect to the rasterizer: a culled segment would not
// have written a fragment (GPU-vs-CPU tests hold the atlas exact with culling on); the
// hat test is the exception by design (it removes hair that would poke through the hat).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_vote : require
#include "shared/raster_math.h"
#include "shared/vertex_list.glsl"
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint OCCLUSION = 0;
layout(constant_id = 1) const uint HAT = 0;
layout(constant_id = 2) const uint COUNT_ATOMICS = 0;  // tests: count the visibility-bit atomics
layout(constant_id = 3) const uint SORT = 1;  // 0: no screen buckets (the raster draws cull_list unsorted)

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 2) readonly buffer ClipVertices { ClipVertex clip[]; };
layout(std430, binding = 3) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 4) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 5) readonly buffer OccDepth { float occ_depth[]; };
layout(std430, binding = 6) buffer CullState { CULL_STATE_MEMBERS; };
layout(std430, binding = 7) buffer SegmentVisible { uint segment_visible[]; };
layout(std430, binding = 8) writeonly buffer CullList { uint cull_list[]; };
layout(std430, binding = 9) writeonly buffer SegmentBucket { uint segment_bucket[]; };
layout(std430, binding = 10) buffer SortHist { uint sort_hist[]; };
layout(push_constant) uniform Push { ModelPush pc; };

const uint MAX_OCCLUSION_BLOCKS = 64;  // larger footprints skip the occlusion test (kept)

bool in_hat_box(vec3 p) { return all(lessThanEqual(abs((frame.hat_box * vec4(p, 1.0)).xyz), vec3(1.0))); }
bool in_hat_sphere(vec3 p) { return distance(p, frame.hat_sphere.xyz) < frame.hat_sphere.w; }

void main() {
    ModelGpu m = models[pc.model];
    uint seg = gl_GlobalInvocationID.x;
    uint v = m.vertices.x + seg;
    uint stride = max(m.draw.x, 1u);
    ivec2 plo = ivec2(0), phi = ivec2(0);
    uint bucket = 0u;
    bool visible = false;
    // No early return: every lane takes part in the subgroup operations below.
    if (seg < m.vertices.y) {
        uint f0 = vertex_flags[v];
        uint span = segment_span(stride, f0, (stride > 1u && (f0 & VERTEX_HAS_NEXT) != 0u) ? vertex_flags[v + 1u] : 0u);
        uint r = m.render.x + seg;  // the drawn-vertex slot
        ivec4 c0 = clip_data(clip[r]), c1 = clip_data(clip[r + max(span, 1u)]);
        visible = span > 0u && ((c0.z >> 16) & 1) == 1 && ((c1.z >> 16) & 1) == 1;
        ivec2 p0 = c0.xy >> SUBPIXEL_BITS, p1 = c1.xy >> SUBPIXEL_BITS;
        plo = min(p0, p1);
        phi = max(p0, p1);
        // The rasterizer's footprint in full-resolution pixels lies within this margin of the
        // vertices' pixels for any downscale up to the bound (half width, pad, shift rounding).
        float r_px = max(intBitsToFloat(c0.w), intBitsToFloat(c1.w));
        int margin = int(ceil(min(r_px, 4096.0))) + 3 + (3 << cull_globals.x);
        ivec2 lo = plo - margin, hi = phi + margin, screen = ivec2(frame.screen.xy);
        if ((frame.cull.x & CULL_FRUSTUM) != 0u && (hi.x < 0 || hi.y < 0 || lo.x >= screen.x || lo.y >= screen.y))
            visible = false;
        if (OCCLUSION == 1u && visible && all(greaterThanEqual(lo, ivec2(0))) && all(lessThan(hi, screen))) {
            uvec2 b0 = uvec2(lo) / OCCLUSION_BLOCK, b1 = uvec2(hi) / OCCLUSION_BLOCK;
            uint bw = (frame.screen.x + OCCLUSION_BLOCK - 1u) / OCCLUSION_BLOCK;
            if ((b1.x - b0.x + 1u) * (b1.y - b0.y + 1u) <= MAX_OCCLUSION_BLOCKS) {
                float occluder = 0.0;
                for (uint by = b0.y; by <= b1.y; ++by)
                    for (uint bx = b0.x; bx <= b1.x; ++bx) occluder = max(occluder, occ_depth[by * bw + bx]);
                // Fragments interpolate the endpoints' depths: none is nearer than the nearer one.
                uint d16 = min(uint(c0.z) & 0xFFFFu, uint(c1.z) & 0xFFFFu);
                if (depth16_to_view(d16, m.depth_range) >= occluder) visible = false;
            }
        }
        if (HAT == 1u && visible && (frame.cull.x & CULL_HAT) != 0u) {
            vec3 w0 = positions[v].xyz, w1 = positions[v + span].xyz;
            if (in_hat_box(w0) && in_hat_box(w1) && !in_hat_sphere(w0) && !in_hat_sphere(w1)) visible = false;
        }
        ivec2 mid = clamp((p0 + p1) >> 1, ivec2(0), screen - 1);
        bucket = uint(mid.y) / SORT_BUCKET * frame.cull.y + uint(mid.x) / SORT_BUCKET;
    }

    // Visibility bits: one atomicOr per subgroup and 32-bit word (one word per subgroup of
    // up to 32 lanes: the model's bits start at a word boundary).
    uint word = segment_visible_word(m.vertices, seg);
    bool pending = visible;
    while (subgroupAny(pending)) {
        uint w = subgroupMin(pending ? word : 0xFFFFFFFFu);
        uint bits = subgroupOr(pending && word == w ? 1u << (seg % 32u) : 0u);
        if (subgroupElect()) {
            atomicOr(segment_visible[w], bits);
            if (COUNT_ATOMICS == 1u) atomicAdd(cull_globals.y, 1u);
        }
        if (word == w) pending = false;
    }

    // Compaction: one atomicAdd per subgroup reserves the subgroup's slots.
    uvec4 ballot = subgroupBallot(visible);
    uint n = subgroupBallotBitCount(ballot);
    if (n == 0u) return;  // uniform
    uint base = 0u;
    if (subgroupElect()) base = atomicAdd(cull[pc.model].args.w, n);
    base = subgroupBroadcastFirst(base);
    ivec2 lo = subgroupMin(visible ? plo : ivec2(0x7fffffff));
    ivec2 hi = subgroupMax(visible ? phi : ivec2(-0x7fffffff));
    if (subgroupElect()) {
        atomicMin(cull[pc.model].bounds.x, lo.x);
        atomicMin(cull[pc.model].bounds.y, lo.y);
        atomicMax(cull[pc.model].bounds.z, hi.x);
        atomicMax(cull[pc.model].bounds.w, hi.y);
    }
    if (!visible) return;
    uint slot = m.render.x + base + subgroupBallotExclusiveBitCount(ballot);
    cull_list[slot] = seg;
    if (SORT == 1u) {
        segment_bucket[slot] = bucket;
        atomicAdd(sort_hist[pc.model * frame.cull.z + bucket], 1u);
    }
}
