#include "pipeline/stages/raster_work.h"

#include <algorithm>

#include "pipeline/core/error.h"
#include "shared/atlas_math.h"
#include "shared/raster_math.h"
#include "shared/raster_rule32.h"

namespace strandlab {

using namespace shader;

namespace {

struct LaneWork {
    uint64_t tests = 0, hits = 0, span_steps = 0;
};

// One segment's tests in the flattened loop over its clipped box, column by column, as
// shaders/stages/raster.comp.glsl steps them (cursor_advance, flattened_loop).
LaneWork segment_work(glm::ivec2 a, glm::ivec2 b, uint32_t da, uint32_t db, int r, glm::ivec2 lo, glm::ivec2 hi,
                      int rule_shift, bool rule32, uint32_t column_exit) {
    LaneWork w;
    const int width = hi.x - lo.x + 1, h = hi.y - lo.y + 1;
    if (!rule32) {
        const int64_t len = isqrt64(int64_t(b.x - a.x) * (b.x - a.x) + int64_t(b.y - a.y) * (b.y - a.y));
        w.tests = uint64_t(width) * uint64_t(h);
        for (int x = lo.x; x <= hi.x; ++x)
            for (int y = lo.y; y <= hi.y; ++y) w.hits += segment_pixel(a, b, da, db, r, len, x, y).hit;
        return w;
    }
    const Rule32 rule = rule32_setup(a, b, da, db, r, rule_shift);
    const bool spans = column_exit == 3;  // counted as the exit's loop finds the hits; its steps below
    if (spans) column_exit = 1;
    const int lead = rule32_lead_rows(rule);
    Edge32 col = rule32_at(rule, a, lo.x, lo.y);
    int first = -1;  // the last column's first hit row
    for (int i = 0; i < width; ++i, col = rule32_step_x(rule, col)) {
        int j = column_exit == 2 ? rule32_lead_start(first, lead, h) : 0;
        Edge32 cur = col;
        for (int k = 0; k < j; ++k) cur = rule32_step_y(rule, cur);
        first = -1;
        bool col_hit = false;
        uint64_t col_hits = 0;
        for (; j < h; ++j, cur = rule32_step_y(rule, cur)) {
            const bool hit = rule32_sample(rule, cur).hit;
            col_hits += hit;
            ++w.tests;
            if (column_exit && !hit && col_hit) break;
            if (hit && !col_hit) first = j;
            col_hit = col_hit || hit;
            w.hits += hit;
        }
        w.span_steps += std::max<uint64_t>(col_hits, 1);
    }
    if (spans) w.tests = w.span_steps;  // span_loop: a step a hit, one for a column without
    return w;
}

}  // namespace

RasterWork raster_work(const CpuRasterInput& in, const std::vector<std::vector<uint32_t>>& lists, uint32_t column_exit,
                       uint32_t warp) {
    if (column_exit > 0 && !in.rule32) fail("internal: raster_work: the column exit needs the 32-bit rule");
    if (warp == 0) fail("internal: raster_work: a warp of 0 lanes");
    RasterWork out;
    const auto& clip = *in.clip;
    for (size_t slot = 0; slot < in.models->size() && slot < lists.size(); ++slot) {
        const ModelGpu& m = (*in.models)[slot];
        const ModelAtlasGpu& place = (*in.model_atlas)[slot];
        if (place.atlas.z == 0) continue;
        const uint32_t shift = place.atlas.y;
        const glm::uvec4 tr = place.tile_rect;
        const glm::ivec2 rect_lo(tr.x * ATLAS_TILE, tr.y * ATLAS_TILE);
        glm::ivec2 rect_hi(int((tr.x + tr.z) * ATLAS_TILE) - 1, int((tr.y + tr.w) * ATLAS_TILE) - 1);
        rect_hi = glm::min(rect_hi, glm::ivec2((int(in.resolution.x) - 1) >> shift, (int(in.resolution.y) - 1) >> shift));
        const std::vector<uint32_t>& list = lists[slot];
        for (size_t w0 = 0; w0 < list.size(); w0 += warp) {
            uint64_t busiest = 0;
            for (size_t i = w0; i < std::min(list.size(), w0 + warp); ++i) {
                const uint32_t seg = list[i];
                if (seg >= m.vertices.y) fail("internal: raster_work: segment {} of model {} beyond its {}", seg, slot, m.vertices.y);
                const uint32_t v = m.vertices.x + seg, stride = std::max(m.draw.x, 1u), f0 = (*in.vertex_flags)[v];
                const uint32_t span =
                    segment_span(stride, f0, (stride > 1 && (f0 & VERTEX_HAS_NEXT)) ? (*in.vertex_flags)[v + 1] : 0u);
                if (span == 0) continue;
                const uint32_t first = m.render.x + seg;
                const glm::ivec4 c0 = clip_data(clip[first]), c1 = clip_data(clip[first + span]);
                if (!((c0.z >> 16) & 1) || !((c1.z >> 16) & 1)) continue;
                const glm::ivec2 a(c0.x >> shift, c0.y >> shift), b(c1.x >> shift, c1.y >> shift);
                const int r = segment_half_width(c0.w, c1.w, shift);
                const int rule_shift = in.rule32 ? rule32_shift(a, b, r) : 0;
                const PixelBox box = raster_box(a, b, r, rule_shift > 0);
                const glm::ivec2 lo = glm::max(box.lo, rect_lo), hi = glm::min(box.hi, rect_hi);
                if (hi.x < lo.x || hi.y < lo.y) continue;
                const LaneWork lw = segment_work(a, b, uint32_t(c0.z) & 0xFFFFu, uint32_t(c1.z) & 0xFFFFu, r, lo, hi,
                                                 rule_shift, in.rule32, column_exit);
                ++out.segments;
                out.tests += lw.tests;
                out.hits += lw.hits;
                busiest = std::max(busiest, lw.tests);
            }
            out.lane_steps += uint64_t(warp) * busiest;
            out.max_tests = std::max(out.max_tests, busiest);
        }
    }
    return out;
}

}  // namespace strandlab
