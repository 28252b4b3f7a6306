// deep-opacity on lavapipe (validation on): the memory formula, occlusion by one strand,
// an analytic slab, the head mesh, small.json against unshadowed, and bad parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "methods/deep_opacity.h"
#include "pipeline/core/assets.h"
#include "pipeline/core/error.h"
#include "pipeline/core/hair_material.h"
#include "pipeline/renderer.h"

using namespace strandlab;

namespace {

gpu::Context& context() {
    static gpu::Context ctx({"", true});
    return ctx;
}

std::string small_scene() { return std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json"; }

std::unique_ptr<VisibilityMethod> deep_opacity(const nlohmann::json& params) {
    auto m = create_method("deep-opacity");
    m->configure(params);
    return m;
}

// A scene with one groom and one light from straight above (and a placeholder mesh entry
// whose geometry the test replaces), whose assets the tests write by hand.
Scene slab_scene(float radius, bool with_mesh,
                 const nlohmann::json& light = {{"type", "directional"}, {"direction", {0, -1, 0}}, {"intensity", 1.0}}) {
    nlohmann::json doc = {
        {"name", "slab"},
        {"resolution", {32, 32}},
        {"camera", {{"position", {0.05, 0.3, 0.05}}, {"target", {0.05, 0.0, 0.05}}, {"up", {0, 0, -1}}}},
        {"meshes", nlohmann::json::array()},
        {"grooms",
         {{{"name", "hair"},
           {"procedural", {{"style", "straight"}, {"strands", 4}, {"segments", 2}}},
           {"material", {{"radius", radius}}}}}},
        {"lights", nlohmann::json::array({light})},
        {"effects", nlohmann::json::array()}};
    if (with_mesh) doc["meshes"].push_back({{"name", "plate"}, {"procedural", "head"}});
    return parse_scene(doc, "slab.json");
}

// A strand along x at height y and depth z, from x = 0 to 0.1.
std::vector<glm::vec3> strand_x(float y, float z, int segments = 16) {
    std::vector<glm::vec3> p;
    for (int i = 0; i <= segments; ++i) p.push_back({0.1f * float(i) / float(segments), y, z});
    return p;
}

Groom make_groom(const std::vector<std::vector<glm::vec3>>& strands) {
    Groom g;
    g.name = "hair";
    g.source = "test";
    g.format = "procedural";
    g.strand_offsets = {0};
    for (auto& s : strands) g.add_strand(s);
    return g;
}

// Transmittance of light `light` at every vertex (0..1) after one frame.
std::vector<float> visibility(const Scene& scene, const SceneAssets& assets, VisibilityMethod& method,
                              uint32_t light = 0) {
    RenderOptions opt;
    Renderer r(context(), scene, assets, method, opt);
    r.run_frame(0.f);
    auto words = gpu::download<uint32_t>(context(), r.resources().get("light_visibility"));
    uint32_t stride = r.setup().visibility_stride;
    size_t n = 0;
    for (auto& m : r.setup().models) n += m.vertex_count;
    std::vector<float> out(n);
    for (size_t v = 0; v < n; ++v) out[v] = float((words[v * stride + light / 4] >> (8 * (light % 4))) & 0xFFu) / 255.f;
    EXPECT_EQ(context().validation_messages, 0);
    return out;
}

float mean(const std::vector<float>& v, size_t lo, size_t hi) {
    double s = 0;
    for (size_t i = lo; i < hi; ++i) s += v[i];
    return float(s / double(hi - lo));
}

}  // namespace

TEST(DeepOpacity, MemoryFormula) {
    auto m = deep_opacity_memory(512, 4, 9);
    EXPECT_EQ(m.layer_bytes, 512ull * 512 * 4 * 9 * 4);
    EXPECT_EQ(m.depth_bytes, 512ull * 512 * 9 * 4);
    EXPECT_EQ(m.total(), 512ull * 512 * 4 * 9 * 4 + 2ull * 512 * 512 * 9 * 4);

    // small.json: one shadowed directional light, an unshadowed point light and the
    // environment's 8 directions; the buffers are exactly what the formula says.
    Scene scene = load_scene(small_scene(), {"resolution=64,64"});
    SceneAssets assets = load_assets(scene);
    for (bool env : {true, false}) {
        auto method = deep_opacity({{"map_size", 64}, {"layers", 3}, {"environment", env}});
        Renderer r(context(), scene, assets, *method, RenderOptions{});
        uint32_t maps = env ? 9 : 1;
        EXPECT_EQ(r.resources().get("dom_layers").size, 64ull * 64 * 3 * maps * 4);
        EXPECT_EQ(r.resources().get("dom_depth").size, 64ull * 64 * maps * 4);
        auto rep = method->report();
        EXPECT_EQ(rep["maps"].get<uint32_t>(), maps);
        EXPECT_EQ(rep["map_memory_bytes"].get<uint64_t>(), deep_opacity_memory(64, 3, maps).total());
    }
}

TEST(DeepOpacity, StrandShadowsTheStrandBelow) {
    // Directional (orthographic map), point and spot lights (perspective maps) above.
    const nlohmann::json lights[] = {
        {{"type", "directional"}, {"direction", {0, -1, 0}}},
        {{"type", "point"}, {"position", {0.05, 0.4, 0.0}}},
        {{"type", "spot"}, {"position", {0.05, 0.4, 0.0}}, {"direction", {0, -1, 0}}, {"angle_deg", 60}}};
    for (auto& light : lights) {
        SCOPED_TRACE(light.dump());
        Scene scene = slab_scene(2e-4f, false, light);
        SceneAssets assets;
        // Strand 0 above strand 1; strand 2 at the same height as 1 but off to the side.
        assets.grooms.push_back(make_groom({strand_x(0.02f, 0.0f), strand_x(0.0f, 0.0f), strand_x(0.0f, 0.05f)}));
        auto method = deep_opacity({{"map_size", 64}});
        auto vis = visibility(scene, assets, *method);
        const size_t n = 17;
        float top = mean(vis, 0, n), below = mean(vis, n, 2 * n), side = mean(vis, 2 * n, 3 * n);
        for (float v : vis) {
            EXPECT_TRUE(std::isfinite(v));
            EXPECT_GE(v, 0.f);
            EXPECT_LE(v, 1.f);
        }
        EXPECT_GT(top, 0.97f);
        EXPECT_GT(side, 0.97f);
        EXPECT_LT(below, side - 0.05f);
        // Interior vertices one by one (a point light's rays spread: the ends may miss).
        for (size_t i = n + 4; i < 2 * n - 4; ++i) EXPECT_LT(vis[i], vis[i + n]) << "vertex " << i;
    }
}

TEST(DeepOpacity, LayersMatchTheAnalyticCrossings) {
    // Two slabs of parallel strands 1 mm apart (radius 0.4 mm) at y = 5 cm and y = 0, lit
    // from above, and thin probe strands (radius 20 um, 1 cm apart) between them at 3 cm:
    // a vertical ray through the top slab crosses 2r/spacing = 0.8 fibres on average, so
    // the probes should see t^0.8, whatever lies below them.
    const float r = 4e-4f, spacing = 1e-3f, probe_r = 2e-5f;
    Scene scene = slab_scene(r, false);
    std::vector<std::vector<glm::vec3>> strands;
    for (int i = 0; i <= 100; ++i) strands.push_back(strand_x(0.05f, spacing * i, 8));
    for (int i = 0; i <= 100; ++i) strands.push_back(strand_x(0.f, spacing * i, 8));
    for (int i = 1; i < 10; ++i) strands.push_back(strand_x(0.03f, 0.01f * i, 8));
    SceneAssets assets;
    assets.grooms.push_back(make_groom(strands));
    Groom& g = assets.grooms[0];
    g.thickness.assign(g.vertex_count(), r);
    std::fill(g.thickness.begin() + 2 * 101 * 9, g.thickness.end(), probe_r);
    float t = fibre_transmittance(scene.grooms[0].material);
    float expected = std::pow(t, 2.f * r / spacing);
    ASSERT_LT(expected, 0.9f);

    // Interior vertices of a range of strands (the map's edge texels see the slabs' edges).
    auto interior = [](const std::vector<float>& vis, size_t s0, size_t s1) {
        std::vector<float> out;
        for (size_t s = s0; s < s1; ++s)
            for (size_t k = 2; k <= 6; ++k) out.push_back(vis[s * 9 + k]);
        return mean(out, 0, out.size());
    };
    std::vector<float> error;
    for (int layers : {1, 4, 16}) {
        auto method = deep_opacity({{"map_size", 48}, {"layers", layers}, {"layer_spacing", 0.1}});
        auto vis = visibility(scene, assets, *method);
        float top = interior(vis, 10, 91), bottom = interior(vis, 111, 192), probe = interior(vis, 202, 211);
        EXPECT_GT(top, 0.95f) << layers << " layers";
        EXPECT_LE(bottom, probe + 0.01f) << layers << " layers";
        error.push_back(std::abs(probe - expected));
        printf("%d layers: top %.3f probe %.3f bottom %.3f (analytic probe %.3f)\n", layers, top, probe, bottom, expected);
    }
    // With 1 or 4 layers of 10% of the depth the probes lie in the open-ended last layer,
    // which also holds the bottom slab (t^1.6); 16 layers separate them.
    EXPECT_LE(error[1], error[0] + 0.01f);
    EXPECT_LE(error[2], error[1] + 0.01f);
    EXPECT_GT(error[0], 0.1f);
    EXPECT_LT(error[2], 0.05f) << "expected " << expected;
}

TEST(DeepOpacity, HeadMeshBlocksTheLight) {
    Scene scene = slab_scene(4e-5f, true);
    SceneAssets assets;
    // A plate over x in [0, 0.05] at y = 0.03 covers the first half of the strand below.
    Mesh plate;
    plate.name = "plate";
    plate.positions = {{-0.01f, 0.03f, -0.01f}, {0.05f, 0.03f, -0.01f}, {0.05f, 0.03f, 0.06f}, {-0.01f, 0.03f, 0.06f}};
    plate.indices = {0, 1, 2, 0, 2, 3};
    plate.compute_normals();
    assets.meshes.push_back(plate);
    assets.grooms.push_back(make_groom({strand_x(0.0f, 0.0f), strand_x(0.0f, 0.05f)}));
    auto method = deep_opacity({{"map_size", 64}});
    auto vis = visibility(scene, assets, *method);
    for (size_t s = 0; s < 2; ++s)
        for (size_t k = 0; k <= 16; ++k) {
            float x = 0.1f * float(k) / 16.f, v = vis[s * 17 + k];
            if (x < 0.04f) {
                EXPECT_EQ(v, 0.f) << "strand " << s << " x " << x;
            } else if (x > 0.06f) {
                EXPECT_GT(v, 0.95f) << "strand " << s << " x " << x;
            }
        }
}

TEST(DeepOpacity, SmallSceneIsFiniteAndDarkerThanUnshadowed) {
    Scene scene = load_scene(small_scene(), {"resolution=128,128", "grooms[0].material.dual_scattering=false"});  // single scattering: never brighter than unshadowed
    SceneAssets assets = load_assets(scene);
    RenderOptions opt;
    opt.warmup_frames = 0;
    opt.timed_frames = 1;
    auto unshadowed = create_method("unshadowed");
    Renderer r0(context(), scene, assets, *unshadowed, opt);
    Image base = r0.render().image;
    auto base_shaded = r0.read_shaded();
    auto method = deep_opacity({{"map_size", 256}});
    Renderer r(context(), scene, assets, *method, opt);
    RenderResult res = r.render();
    auto shaded = r.read_shaded();
    EXPECT_EQ(context().validation_messages, 0);
    ASSERT_EQ(res.image.data.size(), base.data.size());
    size_t darker = 0;
    for (size_t i = 0; i < base.data.size(); ++i) {
        ASSERT_TRUE(std::isfinite(res.image.data[i]));
        EXPECT_LE(res.image.data[i], base.data[i] + 1e-4f) << "value " << i;
        darker += res.image.data[i] < base.data[i] - 1e-3f;
    }
    EXPECT_GT(darker, 100u);
    // On the hair itself (per-vertex radiance): clearly darker.
    double sum = 0, sum_base = 0;
    for (size_t v = 0; v < shaded.size(); ++v)
        for (int c = 0; c < 3; ++c) {
            ASSERT_TRUE(std::isfinite(shaded[v][c]));
            EXPECT_LE(shaded[v][c], base_shaded[v][c] * 1.0001f + 1e-6f);
            sum += shaded[v][c];
            sum_base += base_shaded[v][c];
        }
    EXPECT_LT(sum, 0.8 * sum_base);
    EXPECT_NE(std::find(res.pass_names.begin(), res.pass_names.end(), "dom_accumulate"), res.pass_names.end());

    // The unshadowed point light (index 1) keeps 1; the directional light does not.
    auto words = gpu::download<uint32_t>(context(), r.resources().get("light_visibility"));
    uint32_t stride = r.setup().visibility_stride;
    size_t shadowed = 0, n = r.setup().models[0].vertex_count;
    for (size_t v = 0; v < n; ++v) {
        EXPECT_EQ((words[v * stride] >> 8) & 0xFFu, 255u);
        shadowed += (words[v * stride] & 0xFFu) < 128u;
    }
    EXPECT_GT(shadowed, n / 10);
}

TEST(DeepOpacity, BadParametersGiveClearErrors) {
    // The method's table (pipeline/core/params.h) refuses them when they are set.
    auto expect_error = [](const nlohmann::json& p, const std::string& what) {
        try {
            deep_opacity(p);
            ADD_FAILURE() << "no error for " << p.dump();
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
    };
    expect_error({{"layers", 0}}, "method 'deep-opacity': parameter 'layers' must be an integer 1..16 (got 0)");
    expect_error({{"layers", 17}}, "'layers'");
    expect_error({{"map_size", 8192}}, "'map_size' must be an integer 8..4096 (got 8192)");
    expect_error({{"layer_spacing", 0.0}}, "'layer_spacing' must be a number (0, 1]");
    expect_error({{"max_lights", 0}}, "'max_lights'");
    expect_error({{"mesh_bias", -1.0}}, "'mesh_bias'");
    expect_error({{"layers", "four"}}, "'layers' must be an integer");

    // Through the renderer: max_lights guards memory.
    Scene scene = load_scene(small_scene(), {"resolution=32,32"});
    SceneAssets assets = load_assets(scene);
    auto few = deep_opacity({{"max_lights", 4}});
    try {
        Renderer(context(), scene, assets, *few, RenderOptions{});
        ADD_FAILURE() << "max_lights=4 accepted 9 maps";
    } catch (const Error& e) {
        std::string msg = e.what();
        EXPECT_EQ(msg.rfind(scene.path.string(), 0), 0u) << msg;
        EXPECT_NE(msg.find("max_lights=4"), std::string::npos) << msg;
    }
}
