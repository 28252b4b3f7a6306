// The experiment runner: renders a suite of scenes with every method over parameter
// sweeps, compares each image with both references (path-traced and exact-visibility),
// and writes a CSV, per-image PNGs and error heatmaps; plots come from the CSV
// (experiments/figures/plot_accuracy.py).
#pragma once
#include <filesystem>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace strandlab {

struct ExperimentOptions {
    std::filesystem::path config;
    std::filesystem::path out;       // overrides the config's "out"
    std::string device;
    bool plots = true;               // run the plotting script after the CSV
};

// Runs the experiment; returns the number of rows written. Errors name the config file.
size_t run_experiment(const ExperimentOptions& opt);

void add_experiment_command(CLI::App& app);

}  // namespace strandlab
