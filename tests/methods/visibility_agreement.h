// Agreement of two per-vertex visibility buffers (8-bit transmittance per light, four per
// word) over the scene's shadow-casting lights: shared by the baked-sh motion and re-bake tests.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "methods/reference/transmittance_error.h"
#include "pipeline/renderer.h"

namespace strandlab::test {

struct Agreement {
    int max_steps = 0;        // largest |difference|, in 1/255 steps
    double within_one = 0;    // fraction of (vertex, shadow-casting light) pairs within 1/255
    double mae = 0;
    uint64_t pairs = 0;
};

inline Agreement compare_visibility(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b, const Scene& scene, float time) {
    const auto lights = frame_lights(scene, time);
    const uint32_t stride = (uint32_t(lights.size()) + 3) / 4;
    std::vector<bool> shadow;
    for (auto& l : lights) shadow.push_back(l.radiance_shadows.w != 0.f);
    EXPECT_EQ(a.size(), b.size());
    Agreement g;
    uint64_t within = 0;
    for (size_t v = 0; v < a.size() / stride; ++v)
        for (uint32_t l = 0; l < lights.size(); ++l) {
            if (!shadow[l]) continue;
            const int x = int((a[v * stride + l / 4] >> (8 * (l % 4))) & 255u);
            const int y = int((b[v * stride + l / 4] >> (8 * (l % 4))) & 255u);
            g.max_steps = std::max(g.max_steps, std::abs(x - y));
            within += std::abs(x - y) <= 1;
            ++g.pairs;
        }
    g.within_one = double(within) / double(std::max<uint64_t>(g.pairs, 1));
    g.mae = transmittance_error(a, b, uint32_t(a.size() / stride), stride, shadow).mae;
    return g;
}

}  // namespace strandlab::test
