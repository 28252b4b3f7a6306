// Runtime image output: PNG previews (stb) and PFM (lossless float, for the runtime-only
// binary that has no OpenEXR). EXR lives on the offline side (io/offline/exr_io.h).
#pragma once
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "pipeline/core/image.h"

namespace strandlab {

// The fixed preview tonemap used everywhere (PNG previews, FLIP's LDR input): exposure
// 2^stops, then the ACES fit of Narkowicz 2015, then the sRGB transfer curve; returns [0,1].
float tonemap_channel(float linear, float exposure_stops = 0.f);

// Writes a tonemapped 8-bit sRGB PNG. Throws strandlab::Error naming the file on failure.
void write_png(const std::filesystem::path& file, const Image& img, float exposure_stops = 0.f);
// Writes an 8-bit PNG of an image already in [0,1] display values (heatmaps, plots).
void write_png_display(const std::filesystem::path& file, const Image& img);
void write_pfm(const std::filesystem::path& file, const Image& img);
Image read_pfm(const std::filesystem::path& file);

// Writes a linear render as stem + its extension and returns the file (the offline side's
// EXR writer, OfflineServices::image_writer; the runtime writes PFM).
using LinearImageWriter =
    std::function<std::filesystem::path(const std::filesystem::path& stem, const Image&, const std::map<std::string, std::string>&)>;

}  // namespace strandlab
