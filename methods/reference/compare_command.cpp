// `strandlab compare TEST REF [--json F] [--heatmap F.png] [--metric flip|relmse]`:
// prints RMSE, relMSE, SMAPE and FLIP of TEST against REF, writes them as JSON and a
// colour-mapped per-pixel error map. FLIP is NVIDIA's (flip.h): HDR-FLIP for linear inputs
// (.exr, .pfm), with its exposure range from REF, and LDR-FLIP for 8-bit sRGB inputs (.png).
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

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"  // stb_image: static functions we do not call
#include <stb_image.h>
#pragma GCC diagnostic pop

namespace strandlab {
namespace {

struct CompareOptions {
    std::string test, ref, json, heatmap, metric = "flip";
    float heatmap_max = 1.f;
};

std::string lower_extension(const std::string& file) {
    std::string ext = std::filesystem::path(file).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// 8-bit (or 16-bit, reduced to 8 as NVIDIA's tool does) PNG as sRGB values / 255, RGB.
Image read_png_srgb(const std::string& file) {
    int w = 0, h = 0, n = 0;
    unsigned char* px = stbi_load(file.c_str(), &w, &h, &n, 3);
    if (!px) fail_file(file, "cannot read PNG ({})", stbi_failure_reason());
    Image img(w, h, 3);
    for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = px[i] / 255.f;
    stbi_image_free(px);
    return img;
}

Image read_image_by_extension(const std::string& file) {
    const std::string ext = lower_extension(file);
    if (ext == ".exr") return read_exr(file);
    if (ext == ".pfm") return read_pfm(file);
    if (ext == ".png") return read_png_srgb(file);
    fail_file(file, "unsupported image type '{}' (.exr, .pfm or .png expected)", ext);
}

void run_compare(const CompareOptions& o) {
    const bool ldr = lower_extension(o.test) == ".png";
    if (ldr != (lower_extension(o.ref) == ".png"))
        fail("compare: {} and {} must both be PNG (sRGB, LDR-FLIP) or both linear (.exr/.pfm, HDR-FLIP)", o.test, o.ref);
    const FlipInput flip_input = ldr ? FlipInput::srgb_ldr : FlipInput::linear_hdr;
    const Image test = read_image_by_extension(o.test), ref = read_image_by_extension(o.ref);
    const ImageMetrics m = compute_metrics(test, ref, o.test, o.ref, flip_input);
    fmt::print("{} vs {} ({}x{})\n", o.test, o.ref, m.width, m.height);
    fmt::print("  RMSE    {:.6g}\n  relMSE  {:.6g}\n  SMAPE   {:.6g}\n  FLIP    {:.6g}\n", m.rmse, m.relmse, m.smape, m.flip_mean);
    if (ldr)
        fmt::print("  (LDR-FLIP of the sRGB PNGs)\n");
    else
        fmt::print("  (HDR-FLIP, exposures {:.4f} to {:.4f}, {} of them)\n", m.flip_exposures.start, m.flip_exposures.stop,
                   m.flip_exposures.count);

    if (!o.json.empty()) {
        nlohmann::ordered_json j = {{"test", o.test},   {"ref", o.ref},       {"width", m.width}, {"height", m.height},
                                    {"rmse", m.rmse},   {"relmse", m.relmse}, {"smape", m.smape}, {"flip", m.flip_mean}};
        if (!ldr)
            j["flip_exposures"] = {{"start", m.flip_exposures.start}, {"stop", m.flip_exposures.stop}, {"count", m.flip_exposures.count}};
        std::ofstream f(o.json);
        if (!f) fail_file(o.json, "cannot open for writing");
        f << j.dump(2) << '\n';
        f.close();
        if (!f) fail_file(o.json, "write failed");
    }
    if (!o.heatmap.empty()) {
        const Image err = o.metric == "relmse" ? per_pixel_relmse(test, ref, o.test, o.ref)
                          : ldr                 ? compute_flip_ldr(test, ref).map
                                                : compute_flip(test, ref).map;
        write_png_display(o.heatmap, make_error_heatmap(err, o.heatmap_max));
    }
}

}  // namespace

void add_compare_command(CLI::App& app) {
    auto opts = std::make_shared<CompareOptions>();
    CLI::App* cmd = app.add_subcommand("compare",
                                       "Error metrics (RMSE, relMSE, SMAPE, FLIP) of an image against a reference. FLIP is NVIDIA's: "
                                       "HDR-FLIP (exposure range from the reference, ACES) for linear images, LDR-FLIP for sRGB PNGs");
    cmd->add_option("test", opts->test, "Test image (.exr or .pfm, linear; or .png, sRGB)")->required();
    cmd->add_option("ref", opts->ref, "Reference image, of the same kind as the test image")->required();
    cmd->add_option("--json", opts->json,
                    "Write {test, ref, width, height, rmse, relmse, smape, flip} here, and for HDR-FLIP "
                    "flip_exposures {start, stop, count}");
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
