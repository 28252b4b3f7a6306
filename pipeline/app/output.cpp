#include "pipeline/app/output.h"

#include "pipeline/io/image_io.h"

namespace strandlab {

static LinearImageWriter& writer() {
    static LinearImageWriter w = [](const std::filesystem::path& stem, const Image& img,
                                    const std::map<std::string, std::string>&) {
        auto file = std::filesystem::path(stem.string() + ".pfm");
        write_pfm(file, img);
        return file;
    };
    return w;
}

void set_linear_image_writer(LinearImageWriter w) { writer() = std::move(w); }

std::filesystem::path write_linear_image(const std::filesystem::path& stem, const Image& img,
                                         const std::map<std::string, std::string>& attrs) {
    return writer()(stem, img, attrs);
}

}  // namespace strandlab
