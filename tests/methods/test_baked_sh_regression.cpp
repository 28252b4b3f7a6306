// Regression of the shipped method (baked-sh): its error against the committed
// path-traced reference and against the exact-visibility reference must not grow beyond
// 10% (+1e-6) of the committed golden metrics, and its image must not change beyond a
// relMSE of 1e-4 against the committed golden image (the bake is seeded, so the only
// legitimate changes are float rounding differences between drivers).
// Regenerate the goldens after an intended change with:
//   STRANDLAB_UPDATE_GOLDEN=1 build/tests/test_methods --gtest_filter='BakedShRegression*'
// (the path-traced references under results/references/regression/ come from
//  `strandlab reference experiments/scenes/S.json --spp 256 --seed 11 --set resolution=96,96`).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "methods/reference/commands.h"
#include "methods/reference/metrics.h"
#include "methods/reference/path_tracer.h"
#include "methods/visibility_method.h"
#include "pipeline/core/assets.h"
#include "pipeline/io/offline/exr_io.h"
#include "pipeline/renderer.h"

using namespace strandlab;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const fs::path kRoot = STRANDLAB_SOURCE_DIR;
const fs::path kGoldenDir = kRoot / "results/regression/baked-sh";
const std::vector<std::string> kScenes{"small", "small-backlit"};
const json kParams = {{"rays", 32}, {"order", 2}};
constexpr double kMetricTolerance = 0.10;
constexpr double kImageTolerance = 1e-4;

Image render(gpu::Context& ctx, const Scene& scene, const SceneAssets& assets, const std::string& name,
             const json& params) {
    auto m = create_method(name);
    m->configure(params);
    RenderOptions opt;
    opt.warmup_frames = 0;
    opt.timed_frames = 1;
    Renderer r(ctx, scene, assets, *m, opt);
    return r.render().image;
}

}  // namespace

TEST(BakedShRegression, ErrorAndImageStayAtTheGolden) {
    install_offline_side();
    bool update = std::getenv("STRANDLAB_UPDATE_GOLDEN") != nullptr;
    json golden;
    if (!update) {
        std::ifstream f(kGoldenDir / "golden.json");
        ASSERT_TRUE(f) << "missing " << (kGoldenDir / "golden.json");
        golden = json::parse(f);
    }
    gpu::Context ctx({"", true});
    json out = {{"method", "baked-sh"}, {"params", kParams}, {"scenes", json::object()}};
    for (auto& name : kScenes) {
        SCOPED_TRACE(name);
        Scene scene = load_scene(kRoot / "experiments/scenes" / (name + ".json"), {"resolution=96,96"});
        SceneAssets assets = load_assets(scene);
        ExrAttributes attrs;
        Image ref_path = read_exr(kRoot / "results/references/regression" / (name + "-path.exr"), &attrs);
        // A changed scene invalidates its committed reference (DESIGN.md, References).
        ASSERT_EQ(attrs["scene_hash"], scene_hash(scene))
            << name << "-path.exr is stale: rerender it (see the comment at the top of this file)";
        Image ref_vis = render(ctx, scene, assets, "exact-visibility", json::object());
        Image img = render(ctx, scene, assets, "baked-sh", kParams);
        ImageMetrics mp = compute_metrics(img, ref_path, "baked-sh", "path reference");
        ImageMetrics mv = compute_metrics(img, ref_vis, "baked-sh", "exact-visibility reference");
        fs::path golden_image = kGoldenDir / (name + ".exr");
        if (update) {
            fs::create_directories(kGoldenDir);
            write_exr(golden_image, img, {{"method", "baked-sh"}, {"scene", name}});
            out["scenes"][name] = {{"relmse_path", mp.relmse}, {"relmse_visibility", mv.relmse},
                                   {"flip_path", mp.flip_mean}, {"flip_visibility", mv.flip_mean}};
            continue;
        }
        const json& g = golden.at("scenes").at(name);
        EXPECT_LE(mp.relmse, g["relmse_path"].get<double>() * (1 + kMetricTolerance) + 1e-6);
        EXPECT_LE(mv.relmse, g["relmse_visibility"].get<double>() * (1 + kMetricTolerance) + 1e-6);
        Image gold = read_exr(golden_image);
        EXPECT_LE(compute_metrics(img, gold, "baked-sh", "golden image").relmse, kImageTolerance);
    }
    if (update) std::ofstream(kGoldenDir / "golden.json") << out.dump(2) << "\n";
    EXPECT_EQ(ctx.validation_messages, 0);
}
