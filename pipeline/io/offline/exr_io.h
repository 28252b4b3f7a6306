// OpenEXR images (offline side): linear half or float RGB(A), with string attributes
// (spp, seed, time, rays/s, scene hash) stored in the header.
#pragma once
#include <filesystem>
#include <map>
#include <string>

#include "pipeline/core/image.h"

namespace strandlab {

using ExrAttributes = std::map<std::string, std::string>;

void write_exr(const std::filesystem::path& file, const Image& img, const ExrAttributes& attrs = {},
               bool half = false);
// Reads RGB or RGBA. Throws strandlab::Error naming the file if it is missing or not an EXR.
Image read_exr(const std::filesystem::path& file, ExrAttributes* attrs = nullptr);

}  // namespace strandlab
