#include "methods/reference/commands.h"
#include "methods/bake/baked_sh_bake.h"
#include "methods/reference/experiment.h"
#include "methods/reference/export_command.h"
#include "methods/bake/sdf_bake.h"

#include "methods/reference/exact_visibility_method.h"
#include "methods/density_volume.h"
#include "pipeline/app/commands.h"
#include "pipeline/app/output.h"
#include "pipeline/io/offline/exr_io.h"
#include "pipeline/io/offline/ply_io.h"

namespace strandlab {

void install_offline_side() {
    // The full binary reads PLY meshes and writes renders as EXR.
    enable_ply_loading();
    density_vdb_writer() = write_vdb;  // `--set dump_vdb=FILE` of the volume methods
    set_linear_image_writer([](const std::filesystem::path& stem, const Image& img,
                               const std::map<std::string, std::string>& attrs) {
        auto file = std::filesystem::path(stem.string() + ".exr");
        write_exr(file, img, ExrAttributes(attrs.begin(), attrs.end()));
        return file;
    });
    register_method("exact-visibility", [] { return std::make_unique<ExactVisibilityMethod>(); });
    install_baked_sh_baker();  // baked-sh bakes in-process when no file is given
}

void add_offline_commands(CLI::App& app) {
    install_offline_side();
    add_reference_command(app);
    add_merge_command(app);
    add_compare_command(app);
    add_bake_command(app);
    add_lod_error_command(app);
    add_baked_motion_command(app);
    add_sdf_bake_command(app);  // `bake-sdf`; also makes OpenVDB the simulation's SDF builder
    add_export_command(app);
    add_experiment_command(app);
}

}  // namespace strandlab
