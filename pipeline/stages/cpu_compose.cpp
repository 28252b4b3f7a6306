#include "pipeline/stages/cpu_compose.h"

#include <algorithm>

#include "shared/atlas_math.h"
#include "shared/compose_math.h"
#include "shared/raster_math.h"
#include "shared/transparent_math.h"

namespace strandlab {

using namespace shader;

Image cpu_compose(const CpuComposeInput& in) {
    Image img(int(in.resolution.x), int(in.resolution.y), 3);
    const auto& clip = *in.clip;
    const auto& shaded = *in.shaded;
    const auto& flags = *in.vertex_flags;
    const CpuAtlas& atlas = *in.atlas;
    std::vector<glm::uvec4> items;
    if (in.items) {
        items.assign(in.items->begin() + 1, in.items->begin() + 1 + (*in.items)[0].x);
    } else {
        for (uint32_t s = 0; s < in.models->size(); ++s) items.push_back(glm::uvec4(COMPOSE_HAIR, s, 0u, 0u));
    }
    const float hair_depth_alpha = in.items ? glm::uintBitsToFloat((*in.items)[0].y) : 2.f;
    if (in.out_depth) in.out_depth->assign(size_t(in.resolution.x) * in.resolution.y, 0.f);
    for (uint32_t y = 0; y < in.resolution.y; ++y)
        for (uint32_t x = 0; x < in.resolution.x; ++x) {
            size_t idx = size_t(y) * in.resolution.x + x;
            glm::vec3 color((*in.mesh_color)[idx]);
            float depth = in.mesh_depth ? (*in.mesh_depth)[idx] : 3.0e38f;
            glm::vec3 eye(0.f), dir(0.f, 0.f, -1.f);
            if (in.frame) {
                eye = glm::vec3(in.frame->eye_focal);
                dir = screen_ray(in.frame->inv_view_proj, eye, glm::vec2(x, y) + 0.5f, glm::vec2(in.resolution));
            }
            for (const glm::uvec4& item : items) {
                if (item.x == COMPOSE_TRANSPARENT) {
                    for (uint32_t q = item.y; q < item.y + item.z; ++q) {
                        const TransparentGpu& tq = (*in.transparents)[q];
                        if (int(x) < tq.screen.x || int(y) < tq.screen.y || int(x) > tq.screen.z || int(y) > tq.screen.w)
                            continue;
                        QuadHit h = quad_hit(tq, eye, dir);
                        if (h.t < 0.f) continue;
                        float z = -(in.frame->view * glm::vec4(eye + h.t * dir, 1.f)).z;
                        float a = h.alpha * soft_fade(depth, z, tq.axis_u.w);
                        color = a * glm::vec3(tq.color) + (1.f - a) * color;
                    }
                    continue;
                }
                const ModelGpu& m = (*in.models)[item.y];
                const ModelAtlasGpu& place = (*in.model_atlas)[item.y];
                if (place.atlas.z == 0) continue;
                uint32_t shift = place.atlas.y;
                const glm::uvec4 tr = place.tile_rect;
                glm::uvec2 t = glm::uvec2(x >> shift, y >> shift) / ATLAS_TILE;
                if (t.x < tr.x || t.y < tr.y || t.x >= tr.x + tr.z || t.y >= tr.y + tr.w) continue;
                glm::uvec2 rect_lo = glm::uvec2(tr.x, tr.y) * ATLAS_TILE;
                glm::uvec2 rect_hi = glm::min(glm::uvec2(tr.x + tr.z, tr.y + tr.w) * ATLAS_TILE - 1u, (in.resolution - 1u) >> shift);
                glm::uvec2 mp = overflow_sample(glm::uvec2(x, y), shift, rect_lo, rect_hi);
                uint32_t p = atlas_index(tr, place.atlas.x, mp);
                uint32_t additive = atlas.coverage[p];
                if (additive == 0 && atlas.layers[p] == PAYLOAD_EMPTY) continue;
                glm::vec4 cov(0.f);
                glm::vec3 rad[3] = {glm::vec3(0.f), glm::vec3(0.f), glm::vec3(0.f)};
                uint32_t n = 0, near16 = 0;
                for (uint32_t k = 0; k < ATLAS_LAYERS; ++k) {
                    uint32_t payload = atlas.layers[size_t(k) * atlas.pixels + p];
                    if (payload == PAYLOAD_EMPTY) break;
                    uint32_t v = m.vertices.x + (payload & SEGMENT_MASK), stride = std::max(m.draw.x, 1u);
                    uint32_t f0 = flags[v];
                    uint32_t span = std::max(segment_span(stride, f0, (stride > 1 && (f0 & VERTEX_HAS_NEXT)) ? flags[v + 1] : 0u), 1u);
                    uint32_t slot = m.render.x + (payload & SEGMENT_MASK);  // the drawn-vertex slot
                    glm::ivec4 c0 = clip_data(clip[slot]), c1 = clip_data(clip[slot + span]);
                    glm::ivec2 a(c0.x >> shift, c0.y >> shift), b(c1.x >> shift, c1.y >> shift);
                    int r = segment_half_width(c0.w, c1.w, shift);
                    int64_t len = isqrt64(int64_t(b.x - a.x) * (b.x - a.x) + int64_t(b.y - a.y) * (b.y - a.y));
                    PixelSample s = segment_pixel(a, b, uint32_t(c0.z) & 0xFFFFu, uint32_t(c1.z) & 0xFFFFu, r, len,
                                                  int(mp.x), int(mp.y));
                    if (n == 0) near16 = s.depth16;
                    cov[int(n)] = s.coverage;
                    rad[n] = glm::mix(shaded[slot], shaded[slot + span], s.t);
                    ++n;
                }
                glm::vec4 hair = compose_pixel(n, cov, rad[0], rad[1], rad[2], float(additive) / float(COVERAGE_SCALE),
                                               in.alpha_degree);
                color = glm::vec3(hair) + (1.f - hair.w) * color;
                if (n > 0 && hair.w >= hair_depth_alpha) depth = std::min(depth, depth16_to_view(near16, m.depth_range));
            }
            for (int c = 0; c < 3; ++c) img.data[idx * 3 + c] = color[c];
            if (in.out_depth) (*in.out_depth)[idx] = depth;
        }
    return img;
}

}  // namespace strandlab
