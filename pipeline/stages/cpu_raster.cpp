#include "pipeline/stages/cpu_raster.h"

#include <algorithm>

#include "shared/atlas_math.h"
#include "shared/raster_math.h"
#include "shared/raster_rule32.h"

namespace strandlab {

using namespace shader;

CpuAtlas cpu_raster(const CpuRasterInput& in) {
    CpuAtlas out;
    out.pixels = in.atlas_pixels;
    out.layers.assign(size_t(ATLAS_LAYERS) * in.atlas_pixels, PAYLOAD_EMPTY);
    out.coverage.assign(in.atlas_pixels, 0);
    const auto& clip = *in.clip;
    for (size_t slot = 0; slot < in.models->size(); ++slot) {
        const ModelGpu& m = (*in.models)[slot];
        const ModelAtlasGpu& place = (*in.model_atlas)[slot];
        if (place.atlas.z == 0) continue;
        uint32_t shift = place.atlas.y;
        const glm::uvec4 tr = place.tile_rect;
        glm::ivec2 rect_lo(tr.x * ATLAS_TILE, tr.y * ATLAS_TILE);
        glm::ivec2 rect_hi(int((tr.x + tr.z) * ATLAS_TILE) - 1, int((tr.y + tr.w) * ATLAS_TILE) - 1);
        // Pixels beyond the screen are never composed: the rectangle stops at its edge.
        rect_hi = glm::min(rect_hi, glm::ivec2((int(in.resolution.x) - 1) >> shift, (int(in.resolution.y) - 1) >> shift));
        for (uint32_t seg = 0; seg < m.vertices.y; ++seg) {
            uint32_t v = m.vertices.x + seg, stride = std::max(m.draw.x, 1u), f0 = (*in.vertex_flags)[v];
            uint32_t span = segment_span(stride, f0, (stride > 1 && (f0 & VERTEX_HAS_NEXT)) ? (*in.vertex_flags)[v + 1] : 0u);
            if (span == 0) continue;
            const uint32_t first = m.render.x + seg;  // the drawn-vertex slot
            glm::ivec4 c0 = clip_data(clip[first]), c1 = clip_data(clip[first + span]);
            if (!((c0.z >> 16) & 1) || !((c1.z >> 16) & 1)) continue;
            glm::ivec2 a(c0.x >> shift, c0.y >> shift), b(c1.x >> shift, c1.y >> shift);
            int r = segment_half_width(c0.w, c1.w, shift);
            uint32_t da = uint32_t(c0.z) & 0xFFFFu, db = uint32_t(c1.z) & 0xFFFFu;
            // Every pixel of the model's rectangle the segment can hit (raster_box): a plain double loop.
            const int rule_shift = in.rule32 ? rule32_shift(a, b, r) : 0;  // not the atlas's `shift`
            const PixelBox box = raster_box(a, b, r, rule_shift > 0);
            glm::ivec2 lo = glm::max(box.lo, rect_lo), hi = glm::min(box.hi, rect_hi);
            auto emit = [&](int x, int y, const PixelSample& s) {
                if (!s.hit) return;
                int fx = x << shift, fy = y << shift;
                if (depth16_to_view(s.depth16, m.depth_range) >= (*in.mesh_depth)[size_t(fy) * in.resolution.x + fx])
                    return;
                uint32_t p = atlas_index(tr, place.atlas.x, glm::uvec2(x, y));
                out.coverage[p] += uint32_t(s.coverage * float(COVERAGE_SCALE) + 0.5f);
                // Keep the three smallest payloads, sorted.
                uint32_t payload = make_payload(s.depth16, seg);
                uint32_t* l = &out.layers[p];
                for (uint32_t k = 0; k < ATLAS_LAYERS; ++k) {
                    uint32_t& slot = l[size_t(k) * in.atlas_pixels];
                    if (payload < slot) std::swap(payload, slot);
                }
            };
            if (hi.x < lo.x || hi.y < lo.y) continue;
            if (in.rule32) {
                // The edge values are stepped from the box's first pixel, column by column.
                Rule32 rule = rule32_setup(a, b, da, db, r, rule_shift);
                Edge32 col = rule32_at(rule, a, lo.x, lo.y);
                for (int x = lo.x; x <= hi.x; ++x, col = rule32_step_x(rule, col)) {
                    Edge32 cur = col;
                    for (int y = lo.y; y <= hi.y; ++y, cur = rule32_step_y(rule, cur)) emit(x, y, rule32_sample(rule, cur));
                }
                continue;
            }
            int64_t len = isqrt64(int64_t(b.x - a.x) * (b.x - a.x) + int64_t(b.y - a.y) * (b.y - a.y));
            for (int y = lo.y; y <= hi.y; ++y)
                for (int x = lo.x; x <= hi.x; ++x) emit(x, y, segment_pixel(a, b, da, db, r, len, x, y));
        }
    }
    return out;
}

}  // namespace strandlab
