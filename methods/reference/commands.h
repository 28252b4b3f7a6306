// Offline subcommands, registered by add_offline_commands() (methods/reference/commands.cpp).
#pragma once
#include <CLI/CLI.hpp>

namespace strandlab {
// Installs the offline side's services into the runtime, once per process (one
// OfflineServices object, methods/offline_services.h: EXR output, PLY input, VDB dumps, the
// OpenVDB SDF builder, in-process and file bakes, the exact-visibility method). Later calls
// do nothing. add_offline_commands() calls it; tests call it too, so both get the same services.
void install_offline_side();
void add_reference_command(CLI::App& app);  // strandlab reference SCENE --spp N --seed S --out DIR [--kind path|visibility]
void add_merge_command(CLI::App& app);      // strandlab merge A.exr B.exr ... --out C.exr
void add_compare_command(CLI::App& app);    // strandlab compare TEST.exr REF.exr [--json F] [--heatmap F.png]
void add_lod_error_command(CLI::App& app);  // strandlab lod-bake-error SCENE (methods/bake)
void add_baked_motion_command(CLI::App& app);  // strandlab baked-motion SCENE... --out DIR (methods/bake)
void add_bake_command(CLI::App& app);       // strandlab bake SCENE --method baked-sh --out FILE [--set k=v] (methods/bake)
}  // namespace strandlab
