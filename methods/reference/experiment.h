// The experiment runner: renders a suite of scenes with every method over parameter
// sweeps on one Vulkan device, times each configuration (median of timed_frames GPU
// frames after warmup_frames), and in the same run compares its image with both
// references (exact visibility at the frame's resolution; path-traced at an integer
// fraction of it, with the reference's own noise) and its per-vertex light_visibility
// with the exact transmittance. Writes results.csv, manifest.json, native-resolution
// crops with error heatmaps; plots come from the CSV (experiments/figures/plot_accuracy.py).
// The folder contract is docs/experiment-results.md; references and bakes are cached by
// scene hash (methods/reference/reference_cache.h).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace strandlab {

struct ExperimentOptions {
    std::filesystem::path config;
    std::filesystem::path out;       // overrides the config's "out"
    std::string device;
    bool plots = true;               // run the plotting script after the CSV
    std::vector<std::string> scenes; // only these scene labels (empty: all)
    bool append = false;             // add rows to an existing results.csv / manifest.json
    bool prepare = false;            // make the references and bakes only (into their caches); no rows
};

// Runs the experiment; returns the number of rows written. Errors name the config file.
size_t run_experiment(const ExperimentOptions& opt);

void add_experiment_command(CLI::App& app);

}  // namespace strandlab
