#include "pipeline/stages/cpu_raster.h"

#include <algorithm>

#include "shared/atlas_math.h"
#include "shared/raster_math.h"
#include "shared/raster_rule32.h"

namespace strandlab {

using namespace shader;

bool cpu_segment(const CpuRasterInput& in, size_t slot, uint32_t seg, CpuSegment& out) {
    const ModelGpu& m = (*in.models)[slot];
    const ModelAtlasGpu& place = (*in.model_atlas)[slot];
    if (place.atlas.z == 0 || seg >= m.vertices.y) return false;
    const uint32_t shift = place.atlas.y;
    const glm::uvec4 tr = place.tile_rect;
    const glm::ivec2 rect_lo(tr.x * ATLAS_TILE, tr.y * ATLAS_TILE);
    glm::ivec2 rect_hi(int((tr.x + tr.z) * ATLAS_TILE) - 1, int((tr.y + tr.w) * ATLAS_TILE) - 1);
    // Pixels beyond the screen are never composed: the rectangle stops at its edge.
    rect_hi = glm::min(rect_hi, glm::ivec2((int(in.resolution.x) - 1) >> shift, (int(in.resolution.y) - 1) >> shift));
    const uint32_t v = m.vertices.x + seg, stride = std::max(m.draw.x, 1u), f0 = (*in.vertex_flags)[v];
    const uint32_t span = segment_span(stride, f0, (stride > 1 && (f0 & VERTEX_HAS_NEXT)) ? (*in.vertex_flags)[v + 1] : 0u);
    if (span == 0) return false;
    const uint32_t first = m.render.x + seg;  // the drawn-vertex slot
    const glm::ivec4 c0 = clip_data((*in.clip)[first]), c1 = clip_data((*in.clip)[first + span]);
    if (!((c0.z >> 16) & 1) || !((c1.z >> 16) & 1)) return false;
    out.a = glm::ivec2(c0.x >> shift, c0.y >> shift);
    out.b = glm::ivec2(c1.x >> shift, c1.y >> shift);
    out.r = segment_half_width(c0.w, c1.w, shift);
    out.da = uint32_t(c0.z) & 0xFFFFu;
    out.db = uint32_t(c1.z) & 0xFFFFu;
    out.rule_shift = in.rule32 ? rule32_shift(out.a, out.b, out.r) : 0;  // not the atlas's `shift`
    const PixelBox box = raster_box(out.a, out.b, out.r, out.rule_shift > 0);
    out.lo = glm::max(box.lo, rect_lo);
    out.hi = glm::min(box.hi, rect_hi);
    return out.hi.x >= out.lo.x && out.hi.y >= out.lo.y;
}

CpuAtlas cpu_raster(const CpuRasterInput& in) {
    CpuAtlas out;
    out.pixels = in.atlas_pixels;
    out.layers.assign(size_t(ATLAS_LAYERS) * in.atlas_pixels, PAYLOAD_EMPTY);
    out.coverage.assign(in.atlas_pixels, 0);
    for (size_t slot = 0; slot < in.models->size(); ++slot) {
        const ModelGpu& m = (*in.models)[slot];
        const ModelAtlasGpu& place = (*in.model_atlas)[slot];
        const uint32_t shift = place.atlas.y;
        const glm::uvec4 tr = place.tile_rect;
        for (uint32_t seg = 0; seg < m.vertices.y; ++seg) {
            CpuSegment g;
            if (!cpu_segment(in, slot, seg, g)) continue;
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
                    uint32_t& slot_payload = l[size_t(k) * in.atlas_pixels];
                    if (payload < slot_payload) std::swap(payload, slot_payload);
                }
            };
            // Every pixel of the box: a plain double loop.
            if (in.rule32) {
                // The edge values are stepped from the box's first pixel, column by column.
                Rule32 rule = rule32_setup(g.a, g.b, g.da, g.db, g.r, g.rule_shift);
                Edge32 col = rule32_at(rule, g.a, g.lo.x, g.lo.y);
                for (int x = g.lo.x; x <= g.hi.x; ++x, col = rule32_step_x(rule, col)) {
                    Edge32 cur = col;
                    for (int y = g.lo.y; y <= g.hi.y; ++y, cur = rule32_step_y(rule, cur)) emit(x, y, rule32_sample(rule, cur));
                }
                continue;
            }
            int64_t len = isqrt64(int64_t(g.b.x - g.a.x) * (g.b.x - g.a.x) + int64_t(g.b.y - g.a.y) * (g.b.y - g.a.y));
            for (int y = g.lo.y; y <= g.hi.y; ++y)
                for (int x = g.lo.x; x <= g.hi.x; ++x) emit(x, y, segment_pixel(g.a, g.b, g.da, g.db, g.r, len, x, y));
        }
    }
    return out;
}

CpuRasterFrame read_cpu_raster_frame(gpu::Context& ctx, Resources& res, const FrameSetup& setup) {
    CpuRasterFrame f;
    f.resolution = setup.resolution;
    f.atlas_pixels = setup.atlas_pixels;
    f.models = gpu::download<ModelGpu>(ctx, res.get("models"));
    f.models.resize(setup.models.size());
    f.placement = gpu::download<ModelAtlasGpu>(ctx, res.get("model_atlas"));
    f.placement.resize(f.models.size());
    f.clip = gpu::download<ClipVertex>(ctx, res.get("clip_vertices"));
    f.flags = gpu::download<uint32_t>(ctx, res.get("vertex_flags"));
    f.depth = gpu::download<float>(ctx, res.get("mesh_depth"));
    return f;
}

}  // namespace strandlab
