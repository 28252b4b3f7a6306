#include "pipeline/app/output.h"

#include "methods/offline_services.h"

namespace strandlab {

std::filesystem::path write_linear_image(const std::filesystem::path& stem, const Image& img,
                                         const std::map<std::string, std::string>& attrs) {
    if (const auto& w = offline_services().image_writer) return w(stem, img, attrs);
    auto file = std::filesystem::path(stem.string() + ".pfm");
    write_pfm(file, img);
    return file;
}

}  // namespace strandlab
