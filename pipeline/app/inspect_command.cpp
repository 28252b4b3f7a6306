// `strandlab inspect FILE [--json]`: loads a groom (.hair, .tfx, .data) or a mesh (.obj,
// .ply) and prints what it holds, so a user can check an asset before writing a scene.
#include <fmt/format.h>

#include <cctype>
#include <memory>
#include <string>

#include "pipeline/app/commands.h"
#include "pipeline/core/error.h"
#include "pipeline/io/describe.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {

namespace {

std::string lower_extension(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

std::string vec_text(const nlohmann::json& v) {
    return fmt::format("({:.4g}, {:.4g}, {:.4g})", v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

void print_table(const nlohmann::json& d) {
    const auto row = [](const char* key, const std::string& value) { fmt::print("  {:<20} {}\n", key, value); };
    fmt::print("{} {}\n", d["kind"].get<std::string>(), d["source"].get<std::string>());
    row("format", d["format"].get<std::string>());
    if (d["kind"] == "groom") {
        row("strands", std::to_string(d["strands"].get<size_t>()) + (d["guides"].get<bool>() ? " (guides)" : ""));
        row("vertices", std::to_string(d["vertices"].get<size_t>()));
        row("segments", std::to_string(d["segments"].get<size_t>()));
        const nlohmann::json& vps = d["vertices_per_strand"];
        row("vertices/strand", fmt::format("min {} max {} mean {:.2f}", vps["min"].get<uint32_t>(),
                                           vps["max"].get<uint32_t>(), vps["mean"].get<double>()));
        row("thickness", d["thickness"].get<bool>()
                             ? fmt::format("per vertex, radius {:.4g} to {:.4g}", d["thickness_range"][0].get<double>(),
                                           d["thickness_range"][1].get<double>())
                             : std::string("uniform (from the material)"));
        if (d.contains("follow_per_guide"))
            row("followers (file)", fmt::format("{} per guide, radius {:.4g}", d["follow_per_guide"].get<uint32_t>(),
                                                d["follow_radius"].get<double>()));
    } else {
        row("triangles", std::to_string(d["triangles"].get<size_t>()));
        row("vertices", std::to_string(d["vertices"].get<size_t>()));
    }
    if (!d["bounds"].is_null()) {
        row("bounds lo", vec_text(d["bounds"]["lo"]));
        row("bounds hi", vec_text(d["bounds"]["hi"]));
    }
}

}  // namespace

void add_inspect_command(CLI::App& app) {
    struct Options {
        std::string file;
        bool json = false;
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand("inspect", "Load a groom (.hair, .tfx, .data) or mesh (.obj, .ply) and describe it");
    cmd->add_option("file", opt->file, "Groom or mesh file")->required();
    cmd->add_flag("--json", opt->json, "Print the description as JSON");
    cmd->callback([opt] {
        const std::filesystem::path file(opt->file);
        const std::string ext = lower_extension(file);
        nlohmann::json d;
        if (ext == ".obj" || ext == ".ply")
            d = describe_mesh(load_mesh(file));
        else if (ext == ".hair" || ext == ".tfx" || ext == ".data")
            d = describe_groom(load_groom(file));
        else
            fail_file(opt->file, "unknown format '{}' (grooms: .hair, .tfx, .data; meshes: .obj, .ply)", ext);
        if (opt->json)
            fmt::print("{}\n", d.dump(2));
        else
            print_table(d);
    });
}

}  // namespace strandlab
