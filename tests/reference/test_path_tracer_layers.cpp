// The path tracer's transparent layers (scene `transparents`): glass panes blend what lies
// behind them in exact depth order, on every path segment, and cast no shadows.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "methods/reference/path_tracer.h"
#include "pipeline/core/assets.h"

namespace strandlab {
namespace {

using nlohmann::json;

json empty_scene(const json& transparents) {
    return {{"resolution", {16, 12}},
            {"camera", {{"position", {0, 0, 1}}, {"target", {0, 0, 0}}, {"fov_y_deg", 30}}},
            {"lights", json::array({{{"type", "environment"}, {"color", {0.4, 0.5, 0.6}}, {"intensity", 1.0}}})},
            {"transparents", transparents}};
}

Image render(const json& doc) {
    Scene scene = parse_scene(doc, "layers.json");
    SceneAssets assets = load_assets(scene);
    PathTracerOptions o;
    o.spp = 2;
    return render_path_traced(scene, assets, o);
}

json pane(float z, const json& color, float opacity) {
    return {{"type", "glass"}, {"name", "pane" + std::to_string(z)}, {"center", {0, 0, z}},
            {"size", {4, 4}}, {"color", color}, {"opacity", opacity}};
}

}  // namespace

TEST(PathTracerLayers, OnePaneBlendsTheBackground) {
    Image img = render(empty_scene(json::array({pane(0.f, {1.0, 0.2, 0.0}, 0.25f)})));
    const glm::vec3 env(0.4f, 0.5f, 0.6f), c(1.0f, 0.2f, 0.0f);
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(img.data[i * 3 + k], 0.25f * c[k] + 0.75f * env[k], 1e-6f);
}

TEST(PathTracerLayers, PanesBlendFrontToBackWhateverTheirSceneOrder) {
    const glm::vec3 env(0.4f, 0.5f, 0.6f), near(0.0f, 1.0f, 0.0f), far(1.0f, 0.0f, 0.0f);
    const glm::vec3 expect = 0.5f * near + 0.5f * (0.4f * far + 0.6f * env);
    for (bool near_first : {true, false}) {
        json ps = near_first ? json::array({pane(0.2f, {0, 1, 0}, 0.5f), pane(-0.2f, {1, 0, 0}, 0.4f)})
                             : json::array({pane(-0.2f, {1, 0, 0}, 0.4f), pane(0.2f, {0, 1, 0}, 0.5f)});
        Image img = render(empty_scene(ps));
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(img.data[k], expect[k], 1e-6f) << near_first;
    }
}

TEST(PathTracerLayers, PaneBehindAnOpaqueWallIsHidden) {
    json doc = empty_scene(json::array({pane(-0.5f, {1, 0, 0}, 0.9f)}));
    // A large procedural floor turned to face the camera, between the pane and the eye.
    doc["meshes"] = json::array({{{"name", "wall"}, {"procedural", "plane"},
                                  {"transform", {{"rotate_deg", {90, 0, 0}}, {"scale", 5}}}}});
    json without = doc;
    without.erase("transparents");
    Image a = render(doc), b = render(without);
    for (size_t i = 0; i < a.data.size(); ++i) ASSERT_FLOAT_EQ(a.data[i], b.data[i]);
}
}  // namespace strandlab
