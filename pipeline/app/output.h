// Where a render's linear image goes: EXR in the full binary (the offline services' image
// writer), PFM in the runtime-only binary.
#pragma once
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "pipeline/io/image_io.h"

namespace strandlab {

// Writes stem + extension; returns the file written.
std::filesystem::path write_linear_image(const std::filesystem::path& stem, const Image& img,
                                         const std::map<std::string, std::string>& attrs);

}  // namespace strandlab
