// Dual scattering in the shade pass on lavapipe: every vertex's shaded colour is the CPU
// evaluation of the same shared code (shaders/shared/dual_scattering.h) from the pass's own
// inputs (positions, the back end's light visibility, the renderer's table), and turning it
// on only ever adds light, most where the hair is deep in shadow.
#include <cmath>

#include "frame_fixture.h"
#include "pipeline/core/hair_material.h"
#include "pipeline/dual_scattering_table.h"
#include "pipeline/renderer.h"

using namespace strandlab;
using namespace strandlab::shader;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;

namespace {

// small.json with its key light only (the point light and environment at 0 are skipped by
// the pass), light brown hair, and dual scattering on or off.
std::vector<std::string> overrides(bool on) {
    return {"resolution=96,96", "grooms[0].procedural.strands=512", "lights[1].intensity=0", "lights[2].intensity=0",
            "grooms[0].material.melanin=0.25", std::string("grooms[0].material.dual_scattering=") + (on ? "true" : "false")};
}

}  // namespace

TEST(DualScatteringGpu, ShadePassMatchesTheCpuEvaluation) {
    RenderOptions exact;  // the shading itself, not its storage
    exact.shaded_format = shader::SHADED_FLOAT;
    FrameRun run(scene_path("small.json"), overrides(true), exact, "deep-opacity");
    auto shaded = run.get<glm::vec3>("shaded");
    auto pos = run.get<glm::vec4>("positions");
    auto flags = run.get<uint32_t>("vertex_flags");
    auto vis = run.get<uint32_t>("light_visibility");
    auto models = run.get<ModelGpu>("models");
    const HairMaterial& mat = run.scene.grooms[0].material;
    ASSERT_TRUE(mat.dual_scattering);
    auto table = dual_scattering_table(mat);
    HairShadingParams p = hair_params(models[0].material0, models[0].material1, models[0].lobe_scale);
    DualScatteringParams d{mat.ds_forward_density, mat.ds_back_density};
    const float t_fibre = models[0].shadow.x;
    ASSERT_EQ(models[0].shadow.y, 1.f);
    auto lights = frame_lights(run.scene, 0.f);
    const LightGpu& key = lights[0];
    ASSERT_EQ(uint32_t(key.direction_type.w) & LIGHT_TYPE_MASK, LIGHT_DIRECTIONAL);
    const glm::vec3 wi = -glm::vec3(key.direction_type), eye = camera_matrices(run.scene, 0.f).eye;
    const uint32_t stride = models[0].vertices.z;
    size_t checked = 0, shadowed = 0;
    double worst = 0.0;
    for (size_t v = 0; v < pos.size(); ++v) {
        glm::vec3 x(pos[v]);
        glm::vec3 next = (flags[v] & VERTEX_HAS_NEXT) ? glm::vec3(pos[v + 1]) : x;
        glm::vec3 prev = (flags[v] & VERTEX_HAS_PREV) ? glm::vec3(pos[v - 1]) : x;
        glm::vec3 dv = next - prev;
        if (glm::dot(dv, dv) <= 1e-24f) continue;
        glm::vec3 t = glm::normalize(dv), wo = glm::normalize(eye - x);
        float vv = float((vis[v * stride] >> 0) & 0xffu) / 255.f;  // light 0, lowest byte
        DualScatteringBin b = dual_scattering_lookup(table, glm::dot(wi, t));
        glm::vec3 s = ds_shading(p, hair_lobes(p, t, wo, wi), b, d, vv, ds_crossings(vv, t_fibre));
        float cos_i = std::sqrt(std::max(1.f - glm::dot(wi, t) * glm::dot(wi, t), 0.f));
        glm::vec3 want = s * glm::vec3(key.radiance_shadows) * cos_i;
        for (int c = 0; c < 3; ++c) {
            double err = std::abs(double(shaded[v][c]) - want[c]) / (std::abs(want[c]) + 1e-3);
            worst = std::max(worst, err);
            ASSERT_LT(err, 5e-3) << "vertex " << v << " channel " << c << ": GPU " << shaded[v][c] << ", CPU " << want[c];
        }
        ++checked;
        if (vv < 0.5f) ++shadowed;
    }
    std::printf("%zu vertices (%zu with visibility < 0.5), worst relative difference %.2e\n", checked, shadowed, worst);
    EXPECT_GT(checked, 4000u);
    EXPECT_GT(shadowed, 500u);  // the comparison covers the scattered path
}

TEST(DualScatteringGpu, OnlyAddsLightMostInShadow) {
    FrameRun off(scene_path("small.json"), overrides(false), {}, "deep-opacity");
    FrameRun on(scene_path("small.json"), overrides(true), {}, "deep-opacity");
    auto a = off.renderer->read_shaded(), b = on.renderer->read_shaded();
    auto vis = off.get<uint32_t>("light_visibility");
    const uint32_t stride = off.get<ModelGpu>("models")[0].vertices.z;
    ASSERT_EQ(a.size(), b.size());
    // Added light over the light without it, summed per group (a per-vertex ratio is
    // dominated by grazing vertices that receive almost nothing).
    double add_lit = 0, base_lit = 0, add_shadow = 0, base_shadow = 0;
    size_t n_lit = 0, n_shadow = 0;
    for (size_t v = 0; v < a.size(); ++v) {
        if (a[v].x <= 0.f) continue;  // LOD-skipped or unlit
        EXPECT_GE(b[v].x, a[v].x * (1.f - 1e-5f)) << v;
        float vv = float(vis[v * stride] & 0xffu) / 255.f;
        if (vv > 0.8f) add_lit += b[v].x - a[v].x, base_lit += a[v].x, ++n_lit;
        if (vv < 0.5f) add_shadow += b[v].x - a[v].x, base_shadow += a[v].x, ++n_shadow;
    }
    const double gain_lit = add_lit / base_lit, gain_shadow = add_shadow / base_shadow;
    ASSERT_GT(n_lit, 100u);
    ASSERT_GT(n_shadow, 50u);
    std::printf("added light over single scattering: lit %.3f, in shadow %.3f\n", gain_lit, gain_shadow);
    EXPECT_GT(gain_shadow, 2.0 * gain_lit);
}
