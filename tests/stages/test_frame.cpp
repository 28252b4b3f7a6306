// End-to-end frame tests on lavapipe (validation on): the first complete frame.
#include <gtest/gtest.h>

#include "methods/visibility_method.h"
#include "pipeline/core/assets.h"
#include "pipeline/renderer.h"

using namespace strandlab;

TEST(Frame, SmallSceneDebug) {
    Scene scene = load_scene(std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json");
    SceneAssets assets = load_assets(scene);
    gpu::Context ctx({"", true});
    auto method = create_method("unshadowed");
    Renderer r(ctx, scene, assets, *method, RenderOptions{});
    r.run_frame(0);
    auto frame = gpu::download<shader::FrameGpu>(ctx, r.resources().get("frame"));
    printf("screen %u %u %u %u lights %u tris %u\n", frame[0].screen.x, frame[0].screen.y, frame[0].screen.z, frame[0].screen.w, frame[0].lights.x, frame[0].lights.y);
    auto mc = gpu::download<glm::vec4>(ctx, r.resources().get("mesh_color"));
    printf("mesh color %f %f %f %f\n", mc[0].x, mc[0].y, mc[0].z, mc[0].w);
    auto models = gpu::download<shader::ModelGpu>(ctx, r.resources().get("models"));
    printf("bounds %d %d %d %d rect %u %u %u %u atlas %u %u %u\n", models[0].screen_bounds.x, models[0].screen_bounds.y, models[0].screen_bounds.z, models[0].screen_bounds.w,
        models[0].tile_rect.x, models[0].tile_rect.y, models[0].tile_rect.z, models[0].tile_rect.w, models[0].atlas.x, models[0].atlas.y, models[0].atlas.z);
    EXPECT_EQ(ctx.validation_messages, 0);
}
