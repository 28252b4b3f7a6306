// Merging independent sample batches of the path tracer (DESIGN.md "References").
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/core/image.h"
#include "pipeline/io/offline/exr_io.h"

namespace strandlab {

// spp-weighted mean sum_i spp_i img_i / sum_i spp_i, accumulated in double. Throws
// strandlab::Error (naming batch i, or names[i] where given) on an empty list, spp <= 0,
// differing sizes or channel counts, or a non-finite pixel.
Image merge_batches(const std::vector<std::pair<Image, int>>& batches, const std::vector<std::string>& names = {});

// `strandlab merge`: reads >= 2 EXRs with an integer "spp" attribute (optional "seed" or
// "seeds", "time_s", "rays"), checks that no seed appears twice, writes the merged image
// with spp = sum, time_s = sum, rays = sum, seeds = comma list. Returns the attributes written.
ExrAttributes merge_exr_files(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out);

}  // namespace strandlab
