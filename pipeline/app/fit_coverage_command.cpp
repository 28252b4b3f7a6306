// `strandlab fit-coverage`: reruns the coverage-to-alpha simulation and fit (the build
// does the same to generate coverage_fit.h) and reports the fit error.
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "coverage_fit.h"
#include "pipeline/app/commands.h"
#include "pipeline/stages/coverage_fit.h"

namespace strandlab {

void add_fit_coverage_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("fit-coverage", "Simulate random opaque lines and fit additive coverage -> alpha");
    auto opt = std::make_shared<CoverageSimOptions>();
    auto json = std::make_shared<bool>(false);
    cmd->add_option("--trials", opt->trials, "Simulated pixels")->capture_default_str()->check(CLI::Range(1, 100000));
    cmd->add_option("--lines", opt->lines, "Lines per pixel")->capture_default_str()->check(CLI::Range(1, 1000));
    cmd->add_option("--width", opt->width_px, "Line width in pixels")->capture_default_str()->check(CLI::Range(0.001, 1.0));
    cmd->add_option("--seed", opt->seed, "Seed")->capture_default_str();
    cmd->add_flag("--json", *json, "Print JSON");
    cmd->callback([opt, json] {
        auto s = simulate_random_lines(*opt);
        nlohmann::json j;
        for (int degree : {2, 5}) {
            auto f = fit_coverage(s, degree);
            j[degree == 2 ? "quadratic" : "quintic"] = {{"coefficients", f.coeffs}, {"x_max", f.x_max},
                                                        {"rms_error", f.rms_error}, {"max_error", f.max_error}};
        }
        j["built_in"] = {{"quadratic_rms", COVERAGE_FIT_QUADRATIC_RMS}, {"quintic_rms", COVERAGE_FIT_QUINTIC_RMS}};
        if (*json) {
            std::cout << j.dump(2) << "\n";
            return;
        }
        for (const char* k : {"quadratic", "quintic"})
            std::cout << fmt::format("{:9s} rms {:.4f} max {:.4f} x_max {:.3f}\n", k, j[k]["rms_error"].get<double>(),
                                     j[k]["max_error"].get<double>(), j[k]["x_max"].get<double>());
    });
}

}  // namespace strandlab
