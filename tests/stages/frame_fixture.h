// Shared set-up for GPU frame tests: a scene (with overrides), its assets, a lavapipe
// context with validation, and a renderer after one frame.
#pragma once
#include <gtest/gtest.h>

#include <memory>

#include "methods/visibility_method.h"
#include "pipeline/core/assets.h"
#include "pipeline/renderer.h"

namespace strandlab::test {

inline std::string scene_path(const std::string& name) {
    return std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/" + name;
}

struct FrameRun {
    Scene scene;
    SceneAssets assets;
    std::unique_ptr<gpu::Context> ctx;
    std::unique_ptr<VisibilityMethod> method;
    std::unique_ptr<Renderer> renderer;

    FrameRun(const std::string& scene_file, const std::vector<std::string>& overrides, RenderOptions opt = {},
             const std::string& method_name = "unshadowed") {
        scene = load_scene(scene_file, overrides);
        assets = load_assets(scene);
        ctx = std::make_unique<gpu::Context>(gpu::ContextOptions{"", true});
        method = create_method(method_name);
        renderer = std::make_unique<Renderer>(*ctx, scene, assets, *method, opt);
        renderer->run_frame(opt.frame);
    }
    ~FrameRun() {
        if (ctx) EXPECT_EQ(ctx->validation_messages, 0) << "Vulkan validation messages were reported";
    }
    template <typename T>
    std::vector<T> get(const std::string& name) {
        // A transient whose bytes a later pass of the frame took holds that pass's data.
        const auto later = renderer->resources().overwritten_by(name);
        if (!later.empty())
            ADD_FAILURE() << "'" << name << "' shares memory with '" << later[0]
                          << "', made after it (transient aliasing): read it with RenderOptions::alias_transients = false";
        return gpu::download<T>(*ctx, renderer->resources().get(name));
    }
};

}  // namespace strandlab::test
