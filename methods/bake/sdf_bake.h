// Offline bake of the head SDF with OpenVDB (tools::meshToSignedDistanceField), sampled to
// the dense grid the runtime reads (pipeline/core/sdf_grid.h). OpenVDB itself is only in
// pipeline/io/offline/sdf_io.cpp. `strandlab bake-sdf SCENE --out FILE` writes the collision mesh's grid for the
// scene's `simulation.sdf_file`; the full binary also installs this as the SDF builder.
#pragma once
#include <CLI/CLI.hpp>

#include "pipeline/core/sdf_grid.h"

namespace strandlab {

DenseSdf bake_sdf_openvdb(const Mesh& mesh, const SdfLayout& layout);
void add_sdf_bake_command(CLI::App& app);

}  // namespace strandlab
