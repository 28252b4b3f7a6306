#include "pipeline/stages/cpu_compose.h"

#include <algorithm>

#include "shared/atlas_math.h"
#include "shared/compose_math.h"
#include "shared/raster_math.h"

namespace strandlab {

using namespace shader;

Image cpu_compose(const CpuComposeInput& in) {
    Image img(int(in.resolution.x), int(in.resolution.y), 3);
    const auto& clip = *in.clip;
    const auto& shaded = *in.shaded;
    const auto& flags = *in.vertex_flags;
    const CpuAtlas& atlas = *in.atlas;
    for (uint32_t y = 0; y < in.resolution.y; ++y)
        for (uint32_t x = 0; x < in.resolution.x; ++x) {
            size_t idx = size_t(y) * in.resolution.x + x;
            glm::vec3 color((*in.mesh_color)[idx]);
            for (const ModelGpu& m : *in.models) {
                if (m.atlas.z == 0) continue;
                uint32_t shift = m.atlas.y;
                glm::uvec2 t = glm::uvec2(x >> shift, y >> shift) / ATLAS_TILE;
                if (t.x < m.tile_rect.x || t.y < m.tile_rect.y || t.x >= m.tile_rect.x + m.tile_rect.z ||
                    t.y >= m.tile_rect.y + m.tile_rect.w)
                    continue;
                glm::uvec2 rect_lo = glm::uvec2(m.tile_rect.x, m.tile_rect.y) * ATLAS_TILE;
                glm::uvec2 rect_hi = glm::min(glm::uvec2(m.tile_rect.x + m.tile_rect.z, m.tile_rect.y + m.tile_rect.w) * ATLAS_TILE - 1u,
                                              (in.resolution - 1u) >> shift);
                glm::uvec2 mp = overflow_sample(glm::uvec2(x, y), shift, rect_lo, rect_hi);
                uint32_t p = atlas_index(m.tile_rect, m.atlas.x, mp);
                uint32_t additive = atlas.coverage[p];
                if (additive == 0 && atlas.layers[p] == PAYLOAD_EMPTY) continue;
                glm::vec4 cov(0.f);
                glm::vec3 rad[3] = {glm::vec3(0.f), glm::vec3(0.f), glm::vec3(0.f)};
                uint32_t n = 0;
                for (uint32_t k = 0; k < ATLAS_LAYERS; ++k) {
                    uint32_t payload = atlas.layers[size_t(k) * atlas.pixels + p];
                    if (payload == PAYLOAD_EMPTY) break;
                    uint32_t v = m.vertices.x + (payload & SEGMENT_MASK), stride = std::max(m.draw.x, 1u);
                    uint32_t f0 = flags[v];
                    uint32_t span = std::max(segment_span(stride, f0, (stride > 1 && (f0 & VERTEX_HAS_NEXT)) ? flags[v + 1] : 0u), 1u);
                    glm::ivec4 c0 = clip[v].data, c1 = clip[v + span].data;
                    glm::ivec2 a(c0.x >> shift, c0.y >> shift), b(c1.x >> shift, c1.y >> shift);
                    int r = segment_half_width(c0.w, c1.w, shift);
                    int64_t len = isqrt64(int64_t(b.x - a.x) * (b.x - a.x) + int64_t(b.y - a.y) * (b.y - a.y));
                    PixelSample s = segment_pixel(a, b, uint32_t(c0.z) & 0xFFFFu, uint32_t(c1.z) & 0xFFFFu, r, len,
                                                  int(mp.x), int(mp.y));
                    cov[int(n)] = s.coverage;
                    rad[n] = glm::mix(glm::vec3(shaded[v]), glm::vec3(shaded[v + span]), s.t);
                    ++n;
                }
                glm::vec4 hair = compose_pixel(n, cov, rad[0], rad[1], rad[2], float(additive) / float(COVERAGE_SCALE),
                                               in.alpha_degree);
                color = glm::vec3(hair) + (1.f - hair.w) * color;
            }
            for (int c = 0; c < 3; ++c) img.data[idx * 3 + c] = color[c];
        }
    return img;
}

}  // namespace strandlab
