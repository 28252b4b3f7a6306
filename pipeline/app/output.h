// Where a render's linear image goes: EXR in the full binary (offline side installs the
// writer at start-up), PFM in the runtime-only binary.
#pragma once
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "pipeline/core/image.h"

namespace strandlab {

using LinearImageWriter =
    std::function<std::filesystem::path(const std::filesystem::path& stem, const Image&, const std::map<std::string, std::string>&)>;
void set_linear_image_writer(LinearImageWriter w);
// Writes stem + extension; returns the file written.
std::filesystem::path write_linear_image(const std::filesystem::path& stem, const Image& img,
                                         const std::map<std::string, std::string>& attrs);

}  // namespace strandlab
