#include "methods/bake/sdf_bake.h"

#include <chrono>
#include <fstream>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "pipeline/core/assets.h"
#include "pipeline/core/error.h"
#include "pipeline/io/offline/sdf_io.h"

namespace strandlab {

DenseSdf bake_sdf_openvdb(const Mesh& mesh, const SdfLayout& layout) { return mesh_to_sdf_openvdb(mesh, layout); }

void add_sdf_bake_command(CLI::App& app) {
    struct Args {
        std::filesystem::path scene, out;
        std::vector<std::string> sets;
    };
    auto a = std::make_shared<Args>();
    auto* cmd = app.add_subcommand("bake-sdf", "Bake the head SDF of a simulated scene with OpenVDB: FILE (+ FILE.json)");
    cmd->add_option("scene", a->scene, "Scene file (JSON)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--out", a->out, "Output SDF file (read by `simulation.sdf_file`)")->required();
    cmd->add_option("--set", a->sets, "Scene key path overrides (simulation.sdf_resolution=96)");
    cmd->callback([a] {
        Scene scene = load_scene(a->scene, a->sets);
        SceneAssets assets = load_assets(scene);
        int mesh = -1;
        for (auto& g : scene.grooms)
            for (size_t i = 0; i < scene.meshes.size(); ++i)
                if (scene.meshes[i].name == g.attach_to) mesh = int(i);
        if (mesh < 0) fail_file(a->scene.string(), "bake-sdf: no groom attaches to a mesh (the collision head)");
        const Mesh& head = assets.meshes[size_t(mesh)];
        auto t0 = std::chrono::steady_clock::now();
        DenseSdf s = bake_sdf_openvdb(head, sdf_layout(head.bounds(), scene.simulation.sdf_resolution));
        double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        write_sdf(a->out, s);
        nlohmann::json j{{"scene", a->scene.string()}, {"mesh", head.name}, {"dims", {s.dims.x, s.dims.y, s.dims.z}},
                         {"voxel", s.voxel}, {"band", s.band}, {"seconds", secs}, {"source", "openvdb"}};
        std::ofstream(a->out.string() + ".json") << j.dump(2) << "\n";
        spdlog::info("bake-sdf: {}x{}x{} voxels of {:.2f} mm in {:.2f} s -> {}", s.dims.x, s.dims.y, s.dims.z,
                     s.voxel * 1e3f, secs, a->out.string());
    });
}

}  // namespace strandlab
