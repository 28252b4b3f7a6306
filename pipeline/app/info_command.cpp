// `strandlab info`: Vulkan devices and versions; `strandlab methods`: methods and parameters.
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "methods/visibility_method.h"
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

void add_methods_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("methods", "Visibility methods and their parameters with defaults");
    auto json = std::make_shared<bool>(false);
    cmd->add_flag("--json", *json, "Print JSON");
    cmd->callback([json] {
        nlohmann::json j = nlohmann::json::array();
        for (auto& name : method_names()) {
            auto m = create_method(name);
            nlohmann::json params = nlohmann::json::array();
            for (auto& p : m->parameters())
                params.push_back({{"name", p.name}, {"default", p.default_value}, {"description", p.description}});
            j.push_back({{"name", name}, {"description", m->description()}, {"parameters", params}});
        }
        if (*json) {
            std::cout << j.dump(2) << "\n";
            return;
        }
        for (auto& m : j) {
            std::cout << m["name"].get<std::string>() << ": " << m["description"].get<std::string>() << "\n";
            for (auto& p : m["parameters"])
                std::cout << fmt::format("    {} = {}  {}\n", p["name"].get<std::string>(), p["default"].dump(),
                                         p["description"].get<std::string>());
        }
    });
}

}  // namespace strandlab
