#include "methods/reference/commands.h"
#include "methods/bake/baked_sh_bake.h"
#include "methods/reference/experiment.h"
#include "methods/reference/export_command.h"
#include "methods/bake/sdf_bake.h"

#include "methods/reference/exact_visibility_method.h"
#include "methods/density_volume.h"
#include "pipeline/app/commands.h"
#include "methods/offline_services.h"
#include "pipeline/io/offline/exr_io.h"
#include "pipeline/io/offline/ply_io.h"
#include "pipeline/io/offline/vdb_io.h"

namespace strandlab {

void install_offline_side() {
    if (offline_services_installed()) return;  // the CLI and a test may both ask
    OfflineServices s;
    s.ply_loader = &load_ply;  // the full binary reads PLY meshes
    s.image_writer = [](const std::filesystem::path& stem, const Image& img,
                        const std::map<std::string, std::string>& attrs) {
        auto file = std::filesystem::path(stem.string() + ".exr");
        write_exr(file, img, ExrAttributes(attrs.begin(), attrs.end()));
        return file;
    };
    s.vdb_writer = write_vdb;            // `--set dump_vdb=FILE` of the volume methods
    s.sdf_builder = bake_sdf_openvdb;    // the simulation's head SDF, as `bake-sdf` builds it
    s.baked_sh_baker = bake_baked_sh_in_process;  // baked-sh without a file bakes in-process
    s.bakes[kBakedVisibilityBake] = bake_baked_sh_file;
    s.methods.push_back({"exact-visibility", [] { return std::make_unique<ExactVisibilityMethod>(); }});
    install_offline_services(std::move(s));
}

void add_offline_commands(CLI::App& app) {
    install_offline_side();
    add_reference_command(app);
    add_merge_command(app);
    add_compare_command(app);
    add_bake_command(app);
    add_lod_error_command(app);
    add_baked_motion_command(app);
    add_sdf_bake_command(app);  // `bake-sdf`
    add_export_command(app);
    add_experiment_command(app);
}

}  // namespace strandlab
