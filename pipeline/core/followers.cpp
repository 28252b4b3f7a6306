// Follower strands around guides, as TressFX does: each follower is its guide shifted by
// a constant offset in the guide's root frame, the offset growing from 30% at the root to
// 100% at the tip so followers stay rooted near the guide and fan out towards the ends.
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/procedural.h"
#include "pipeline/core/rng.h"

namespace strandlab {
using Rng = SplitMix64;

Groom make_followers(const Groom& guides, const Followers& f) {
    guides.validate(guides.source.empty() ? "guide groom" : guides.source);
    if (f.per_guide > 0 && !(f.radius > 0.f && std::isfinite(f.radius)))
        fail("followers: radius must be > 0 (got {})", f.radius);

    Groom out;
    out.name = guides.name;
    out.source = guides.source;
    out.format = guides.format;
    out.guides = false;
    const size_t per = size_t(f.per_guide) + 1;
    if (guides.vertex_count() * per > size_t(UINT32_MAX))
        fail("{}: {} guides x {} followers exceed 2^32 vertices", guides.source, guides.strand_count(), f.per_guide);
    out.positions.reserve(guides.vertex_count() * per);
    out.strand_offsets.reserve(guides.strand_count() * per + 1);
    out.strand_offsets.push_back(0);
    const bool thick = !guides.thickness.empty();
    if (thick) out.thickness.reserve(guides.vertex_count() * per);

    std::vector<float> along;  // arc-length fraction per vertex of the current guide
    for (size_t s = 0; s < guides.strand_count(); ++s) {
        const uint32_t b = guides.strand_offsets[s], n = guides.strand_size(s);
        const glm::vec3* g = &guides.positions[b];

        along.assign(n, 0.f);
        for (uint32_t i = 1; i < n; ++i) along[i] = along[i - 1] + glm::length(g[i] - g[i - 1]);
        const float total = along[n - 1];
        for (uint32_t i = 0; i < n; ++i) along[i] = total > 0.f ? along[i] / total : float(i) / float(n - 1);

        // Root frame: tangent of the first segment and two perpendiculars.
        glm::vec3 t = g[1] - g[0];
        t = glm::length(t) > 0.f ? glm::normalize(t) : glm::vec3(0, -1, 0);
        glm::vec3 a = std::abs(t.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
        glm::vec3 b1 = glm::normalize(glm::cross(t, a));
        glm::vec3 b2 = glm::cross(t, b1);

        Rng rng((f.seed + 1) * 0xD1B54A32D192ED03ull ^ (uint64_t(s) * 0x9E3779B97F4A7C15ull));
        for (size_t k = 0; k < per; ++k) {
            glm::vec3 offset(0.f);
            if (k > 0) {  // k == 0 is the guide itself
                // Uniform in the disc: radius sqrt(u) (area-preserving), angle uniform.
                float rad = f.radius * std::sqrt(rng.uniform());
                float ang = 6.2831853f * rng.uniform();
                offset = rad * (std::cos(ang) * b1 + std::sin(ang) * b2);
            }
            for (uint32_t i = 0; i < n; ++i) {
                out.positions.push_back(g[i] + offset * (0.3f + 0.7f * along[i]));
                if (thick) out.thickness.push_back(guides.thickness[b + i]);
            }
            out.strand_offsets.push_back(uint32_t(out.positions.size()));
        }
    }
    return out;
}

}  // namespace strandlab
