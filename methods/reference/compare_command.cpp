// `strandlab compare TEST REF [--json F] [--heatmap F.png] [--metric flip|relmse]`:
// prints RMSE, relMSE, SMAPE and FLIP of TEST against REF, writes them as JSON and a
// colour-mapped per-pixel error map.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "methods/reference/commands.h"
#include "methods/reference/flip.h"
#include "methods/reference/metrics.h"
#include "pipeline/core/error.h"
#include "pipeline/io/image_io.h"
#include "pipeline/io/offline/exr_io.h"

namespace strandlab {
namespace {

struct CompareOptions {
    std::string test, ref, json, heatmap, metric = "flip";
    float heatmap_max = 1.f;
};

Image read_image_by_extension(const std::string& file) {
    std::string ext = std::filesystem::path(file).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".exr") return read_exr(file);
    if (ext == ".pfm") return read_pfm(file);
    fail_file(file, "unsupported image type '{}' (.exr or .pfm expected)", ext);
}

void run_compare(const CompareOptions& o) {
    const Image test = read_image_by_extension(o.test), ref = read_image_by_extension(o.ref);
    const ImageMetrics m = compute_metrics(test, ref, o.test, o.ref);
    fmt::print("{} vs {} ({}x{})\n", o.test, o.ref, m.width, m.height);
    fmt::print("  RMSE    {:.6g}\n  relMSE  {:.6g}\n  SMAPE   {:.6g}\n  FLIP    {:.6g}\n", m.rmse, m.relmse, m.smape, m.flip_mean);

    if (!o.json.empty()) {
        const nlohmann::ordered_json j = {{"test", o.test},   {"ref", o.ref},       {"width", m.width}, {"height", m.height},
                                  {"rmse", m.rmse},   {"relmse", m.relmse}, {"smape", m.smape}, {"flip", m.flip_mean}};
        std::ofstream f(o.json);
        if (!f) fail_file(o.json, "cannot open for writing");
        f << j.dump(2) << '\n';
        f.close();
        if (!f) fail_file(o.json, "write failed");
    }
    if (!o.heatmap.empty()) {
        const Image err = o.metric == "relmse" ? per_pixel_relmse(test, ref, o.test, o.ref) : compute_flip(test, ref).map;
        write_png_display(o.heatmap, make_error_heatmap(err, o.heatmap_max));
    }
}

}  // namespace

void add_compare_command(CLI::App& app) {
    auto opts = std::make_shared<CompareOptions>();
    CLI::App* cmd = app.add_subcommand("compare", "Error metrics (RMSE, relMSE, SMAPE, FLIP) of an image against a reference");
    cmd->add_option("test", opts->test, "Test image (.exr or .pfm, linear)")->required();
    cmd->add_option("ref", opts->ref, "Reference image (.exr or .pfm, linear)")->required();
    cmd->add_option("--json", opts->json, "Write {test, ref, width, height, rmse, relmse, smape, flip} here");
    cmd->add_option("--heatmap", opts->heatmap, "Write a magma-coloured per-pixel error PNG here");
    cmd->add_option("--metric", opts->metric, "Per-pixel error shown by the heatmap")
        ->check(CLI::IsMember({"flip", "relmse"}))
        ->capture_default_str();
    cmd->add_option("--heatmap-max", opts->heatmap_max, "Error mapped to the top of the colour scale")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->callback([opts] { run_compare(*opts); });
}

}  // namespace strandlab
