#include "pipeline/stages/raster_work.h"

#include <algorithm>

#include "pipeline/core/error.h"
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
    for (size_t slot = 0; slot < in.models->size() && slot < lists.size(); ++slot) {
        const std::vector<uint32_t>& list = lists[slot];
        for (size_t w0 = 0; w0 < list.size(); w0 += warp) {
            uint64_t busiest = 0;
            for (size_t i = w0; i < std::min(list.size(), w0 + warp); ++i) {
                if (list[i] >= (*in.models)[slot].vertices.y)
                    fail("internal: raster_work: segment {} of model {} beyond its {}", list[i], slot, (*in.models)[slot].vertices.y);
                CpuSegment g;
                if (!cpu_segment(in, slot, list[i], g)) continue;
                const LaneWork lw = segment_work(g.a, g.b, g.da, g.db, g.r, g.lo, g.hi, g.rule_shift, in.rule32, column_exit);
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
