// Subcommands of the strandlab CLI. Each add_*_command registers a subcommand (with its
// own --help) whose callback runs it and throws strandlab::Error on bad input.
#pragma once
#include <CLI/CLI.hpp>

namespace strandlab {
// Runtime side (in both executables): render, info, methods, inspect.
void add_render_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_methods_command(CLI::App& app);
void add_effects_command(CLI::App& app);
void add_inspect_command(CLI::App& app);
void add_fit_coverage_command(CLI::App& app);
void add_bench_command(CLI::App& app);  // `bench raster SCENE`: rasterizer variants vs speed of light
inline void add_runtime_commands(CLI::App& app) {
    add_render_command(app);
    add_info_command(app);
    add_methods_command(app);
    add_effects_command(app);
    add_inspect_command(app);
    add_fit_coverage_command(app);
    add_bench_command(app);
}
// Offline side (`strandlab` only): reference, merge, compare, bake, experiment.
void add_offline_commands(CLI::App& app);
}  // namespace strandlab
