// `strandlab info`: Vulkan devices and versions; `strandlab methods` and `strandlab effects`:
// the methods, effects and pipeline options with their parameter tables.
#include <iostream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "methods/visibility_method.h"
#include "pipeline/core/effect_params.h"
#include "pipeline/effect.h"
#include "pipeline/renderer.h"
#include "pipeline/app/commands.h"
#include "pipeline/gpu/context.h"
#include "pipeline/gpu/program.h"

namespace strandlab {

void add_info_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("info", "Vulkan devices, versions and where shaders are read from");
    auto json = std::make_shared<bool>(false);
    cmd->add_flag("--json", *json, "Print JSON");
    cmd->callback([json] {
        nlohmann::json j;
        j["strandlab"] = "0.1";
        j["shader_dir"] = gpu::shader_dir();
        j["devices"] = nlohmann::json::array();
        for (auto& d : gpu::list_devices())
            j["devices"].push_back({{"name", d.name}, {"type", d.type}, {"vulkan", d.api_version},
                                    {"vendor_id", d.vendor_id}, {"device_id", d.device_id}});
#ifdef STRANDLAB_FULL
        j["offline"] = true;
#else
        j["offline"] = false;
#endif
        if (*json) {
            std::cout << j.dump(2) << "\n";
            return;
        }
        std::cout << fmt::format("strandlab {} ({} side)\nshaders: {}\ndevices:\n", j["strandlab"].get<std::string>(),
                                 j["offline"].get<bool>() ? "runtime + offline" : "runtime only", gpu::shader_dir());
        for (auto& d : j["devices"])
            std::cout << fmt::format("  {} ({}, Vulkan {})\n", d["name"].get<std::string>(), d["type"].get<std::string>(),
                                     d["vulkan"].get<std::string>());
    });
}

namespace {

void print_params(const nlohmann::json& params, const std::string& prefix) {
    for (auto& p : params)
        std::cout << fmt::format("    {}{} = {}  ({})  {}\n", prefix, p["name"].get<std::string>(), p["default"].dump(),
                                 p["range"].get<std::string>(), p["description"].get<std::string>());
}

}  // namespace

void add_methods_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("methods", "Visibility methods and their parameters: defaults, ranges, descriptions");
    auto json = std::make_shared<bool>(false);
    cmd->add_flag("--json", *json, "Print JSON");
    cmd->callback([json] {
        nlohmann::json j = nlohmann::json::array();
        for (auto& name : method_names()) {
            auto m = create_method(name);
            j.push_back({{"name", name}, {"description", m->description()}, {"parameters", params_json(m->parameters())}});
        }
        if (*json) {
            std::cout << j.dump(2) << "\n";
            return;
        }
        for (auto& m : j) {
            std::cout << m["name"].get<std::string>() << ": " << m["description"].get<std::string>() << "\n";
            print_params(m["parameters"], "");
        }
        std::cout << "Set one with --set NAME=VALUE (or method.NAME=VALUE).\n";
    });
}

void add_effects_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("effects", "Effects a scene can list, their scene sections' keys, and the pipeline's options");
    auto json = std::make_shared<bool>(false);
    cmd->add_flag("--json", *json, "Print JSON");
    cmd->callback([json] {
        nlohmann::json j = nlohmann::json::object();
        j["effects"] = nlohmann::json::array();
        for (auto& name : registered_effects()) {
            auto e = create_effect(name);
            nlohmann::json sections = nlohmann::json::array();
            for (auto& sec : e->sections())
                sections.push_back({{"section", sec}, {"parameters", params_json(section_params(sec))},
                                    {"structure_keys", section_structure_keys(sec)}});
            j["effects"].push_back({{"name", name}, {"description", e->description()}, {"sections", sections},
                                    {"requires", e->requires_effects()}});
        }
        j["pipeline"] = params_json(pipeline_params());
        j["composition"] = params_json(section_params("composition"));
        if (*json) {
            std::cout << j.dump(2) << "\n";
            return;
        }
        for (auto& e : j["effects"]) {
            std::cout << e["name"].get<std::string>() << ": " << e["description"].get<std::string>();
            if (!e["requires"].empty()) std::cout << " (adds " << fmt::format("{}", fmt::join(e["requires"].get<std::vector<std::string>>(), ", ")) << ")";
            std::cout << "\n";
            for (auto& sec : e["sections"]) {
                const std::string name = sec["section"].get<std::string>();
                print_params(sec["parameters"], name + ".");
                for (auto& k : sec["structure_keys"])
                    std::cout << fmt::format("    {}.{}  (a structure: docs/scene-format.md)\n", name, k.get<std::string>());
            }
        }
        std::cout << "pipeline options (every scene; --set pipeline.NAME=VALUE):\n";
        print_params(j["pipeline"], "pipeline.");
        std::cout << "composition (every scene; scene key `composition`):\n";
        print_params(j["composition"], "composition.");
        std::cout << "An effect's keys are scene keys: set them in the scene file or with --set SECTION.KEY=VALUE.\n";
    });
}

}  // namespace strandlab
