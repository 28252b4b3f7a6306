// Offline subcommands, registered by add_offline_commands() (methods/reference/commands.cpp).
#pragma once
#include <CLI/CLI.hpp>

namespace strandlab {
// Hooks the offline side into the runtime (EXR output, PLY input, VDB dumps, in-process
// bakes, the exact-visibility method). add_offline_commands() calls it; tests call it too.
void install_offline_side();
void add_reference_command(CLI::App& app);  // strandlab reference SCENE --spp N --seed S --out DIR [--kind path|visibility]
void add_merge_command(CLI::App& app);      // strandlab merge A.exr B.exr ... --out C.exr
void add_compare_command(CLI::App& app);    // strandlab compare TEST.exr REF.exr [--json F] [--heatmap F.png]
void add_lod_error_command(CLI::App& app);  // strandlab lod-bake-error SCENE (methods/bake)
void add_baked_motion_command(CLI::App& app);  // strandlab baked-motion SCENE... --out DIR (methods/bake)
void add_bake_command(CLI::App& app);       // strandlab bake SCENE --method baked-sh --out FILE [--set k=v] (methods/bake)
}  // namespace strandlab
