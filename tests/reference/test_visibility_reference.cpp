#include <gtest/gtest.h>
#include <cstdio>
#include "methods/reference/visibility_reference.h"
#include "pipeline/renderer.h"
using namespace strandlab;
TEST(VisDiag, Small) {
    Scene scene = load_scene(std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json");
    SceneAssets assets = load_assets(scene);
    EmbreeScene es(scene, assets);
    auto lights = frame_lights(scene, 0);
    const Groom& g = assets.grooms[0];
    for (int l : {0, 2, 3, 4,5,6,7,8,9}) {
        std::vector<double> sum(17, 0), blocked(17, 0), cnt(17, 0);
        for (size_t s = 0; s < g.strand_count(); ++s)
            for (uint32_t v = g.strand_offsets[s]; v < g.strand_offsets[s + 1]; ++v) {
                int k = v - g.strand_offsets[s];
                auto r = trace_shadow_ray(es, 1, g.positions[v], lights[l], {0, uint32_t(s)}, 4e-5f);
                glm::vec3 c = assets.meshes[0].bounds().center();
                glm::vec3 n = glm::normalize(g.positions[v] - c);
                if (glm::dot(n, -glm::vec3(lights[l].direction_type)) < 0.5f) continue;
                blocked[k] += r.blocked; cnt[k] += 1; sum[k] += shadow_transmittance(r, {0.5f});
            }
        printf("light %d dir %.2f %.2f %.2f:", l, lights[l].direction_type.x, lights[l].direction_type.y, lights[l].direction_type.z);
        for (int k = 0; k < 17; ++k) printf(" %.2f/%.2f", blocked[k] / cnt[k], sum[k] / cnt[k]);
        printf("\n");
    }
}
