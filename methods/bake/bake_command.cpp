// `strandlab bake SCENE --method baked-sh --out FILE [--set k=v]`: the offline bake of a
// method's per-vertex data, written as a file the runtime (also strandlab-rt) reads with
// `render --method baked-sh --set file=FILE`. Writes FILE.json with the bake's statistics.
// Any method whose offline_bake() names a bake of the offline services can be baked.
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "methods/offline_services.h"
#include "methods/reference/commands.h"
#include "pipeline/app/set_overrides.h"
#include "pipeline/core/assets.h"
#include "pipeline/core/error.h"

namespace strandlab {

namespace {

struct BakeArgs {
    std::filesystem::path scene, out;
    std::string method = "baked-sh";
    std::vector<std::string> sets;
    uint32_t threads = 0;
};

void run_bake(const BakeArgs& a) {
    auto method = create_method(a.method);
    // Dispatch on what the method declares it can bake, not on its name.
    const std::string kind = method->offline_bake();
    const auto& bakes = offline_services().bakes;
    if (kind.empty() || !bakes.count(kind)) {
        std::vector<std::string> bakeable;
        for (auto& name : method_names()) {
            const std::string k = create_method(name)->offline_bake();
            if (!k.empty() && bakes.count(k)) bakeable.push_back(name);
        }
        fail("bake: method '{}' has no offline bake (bakeable: {})", a.method, fmt::join(bakeable, ", "));
    }
    const SetOverrides set = split_set_overrides(a.sets, *method);
    if (!set.pipeline.empty())
        fail("bake: --set pipeline.{} is a render option; a bake has none", set.pipeline.begin().key());
    method->configure(set.method);
    Scene scene = load_scene(a.scene, set.scene);
    SceneAssets assets = load_assets(scene);
    if (a.out.has_parent_path()) {
        std::error_code ec;
        std::filesystem::create_directories(a.out.parent_path(), ec);
        if (ec) fail_file(a.out.parent_path().string(), "cannot create the output folder: {}", ec.message());
    }
    nlohmann::json j = bakes.at(kind)(*method, scene, assets, a.out, a.threads);
    j["method"] = a.method;
    j["bake"] = kind;
    j["scene_file"] = a.scene.string();
    j["parameters"] = method->params();
    const std::string json_path = a.out.string() + ".json";
    std::ofstream f(json_path);
    f << j.dump(2) << "\n";
    if (!f) fail_file(json_path, "cannot write");
}

}  // namespace

void add_bake_command(CLI::App& app) {
    auto a = std::make_shared<BakeArgs>();
    auto* cmd = app.add_subcommand("bake", "Bake a method's offline data (baked-sh: per-vertex SH of fibre crossings)");
    cmd->add_option("scene", a->scene, "Scene file (JSON)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--method", a->method, "Method to bake")->capture_default_str();
    cmd->add_option("--out", a->out, "Baked file to write")->required();
    cmd->add_option("--set", a->sets, "key=value: a method parameter (rays, order, miss_bias, mesh_crossings, saturate, seed) "
                                      "or a scene key path");
    cmd->add_option("--threads", a->threads, "Threads (0 = all cores)")->capture_default_str();
    cmd->callback([a] { run_bake(*a); });
}

}  // namespace strandlab
