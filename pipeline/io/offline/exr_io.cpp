// OpenEXR 3 scanline images through the general FrameBuffer API: R,G,B[,A] as FLOAT or
// HALF (the library converts from our float slices), string attributes in the header.
#include "pipeline/io/offline/exr_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <Imath/half.h>

#include <cmath>
#include <cstdint>
#include <vector>
#include <system_error>

#include "pipeline/core/error.h"

namespace strandlab {
namespace {
const char* const kChannelNames[4] = {"R", "G", "B", "A"};
}

void write_exr(const std::filesystem::path& file, const Image& img, const ExrAttributes& attrs, bool half) {
    const std::string name = file.string();
    if (img.width <= 0 || img.height <= 0) fail_file(name, "cannot write an empty image ({}x{})", img.width, img.height);
    if (img.channels != 3 && img.channels != 4) fail_file(name, "EXR output needs 3 or 4 channels, the image has {}", img.channels);
    if (img.data.size() != img.pixel_count() * size_t(img.channels))
        fail_file(name, "image data holds {} floats, expected {}", img.data.size(), img.pixel_count() * img.channels);

    Imf::Header header(img.width, img.height);
    header.compression() = Imf::ZIP_COMPRESSION;  // lossless; references are committed
    for (const auto& [key, value] : attrs) {
        if (key.empty()) fail_file(name, "empty attribute name");
        // Standard attributes (channels, compression, dataWindow, ...) have fixed types.
        if (header.find(key) != header.end()) fail_file(name, "attribute '{}' is reserved by OpenEXR", key);
        header.insert(key, Imf::StringAttribute(value));
    }
    // OutputFile needs slices of the file's pixel type, so half data is converted here.
    std::vector<Imath::half> halves;
    if (half) {
        halves.resize(img.data.size());
        for (size_t i = 0; i < img.data.size(); ++i) {
            const float v = img.data[i];
            if (std::isfinite(v) && std::abs(v) > HALF_MAX)
                fail_file(name, "value {} at pixel {} exceeds the half-float range; write float instead", v, i / size_t(img.channels));
            halves[i] = Imath::half(v);
        }
    }
    const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
    const size_t elem = half ? sizeof(Imath::half) : sizeof(float);
    // const_cast: OpenEXR's Slice takes char* for both directions; the writer only reads.
    char* data = half ? reinterpret_cast<char*>(halves.data()) : reinterpret_cast<char*>(const_cast<float*>(img.data.data()));
    Imf::FrameBuffer fb;
    const size_t xs = elem * img.channels, ys = xs * img.width;
    for (int c = 0; c < img.channels; ++c) {
        header.channels().insert(kChannelNames[c], Imf::Channel(type));
        fb.insert(kChannelNames[c], Imf::Slice(type, data + elem * c, xs, ys));
    }
    try {
        Imf::OutputFile out(name.c_str(), header);
        out.setFrameBuffer(fb);
        out.writePixels(img.height);
    } catch (const std::exception& e) {
        std::error_code ec;
        std::filesystem::remove(file, ec);  // never leave a truncated EXR behind
        fail_file(name, "cannot write EXR: {}", e.what());
    }
}

Image read_exr(const std::filesystem::path& file, ExrAttributes* attrs) {
    const std::string name = file.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) fail_file(name, "no such file");
    try {
        Imf::InputFile in(name.c_str());
        const Imf::Header& header = in.header();
        const Imath::Box2i dw = header.dataWindow();
        const int width = dw.max.x - dw.min.x + 1, height = dw.max.y - dw.min.y + 1;
        if (width <= 0 || height <= 0) fail_file(name, "empty data window");
        for (int c = 0; c < 3; ++c)
            if (!header.channels().findChannel(kChannelNames[c]))
                fail_file(name, "has no '{}' channel (RGB or RGBA expected)", kChannelNames[c]);
        const int channels = header.channels().findChannel("A") ? 4 : 3;

        Image img(width, height, channels);
        const size_t xs = sizeof(float) * channels, ys = xs * width;
        // The slice base is addressed as if the data window started at (0, 0).
        const std::intptr_t origin = -std::intptr_t(dw.min.x) * std::intptr_t(xs) - std::intptr_t(dw.min.y) * std::intptr_t(ys);
        Imf::FrameBuffer fb;
        for (int c = 0; c < channels; ++c) {
            char* base = reinterpret_cast<char*>(img.data.data()) + sizeof(float) * c + origin;
            fb.insert(kChannelNames[c], Imf::Slice(Imf::FLOAT, base, xs, ys));
        }
        in.setFrameBuffer(fb);
        in.readPixels(dw.min.y, dw.max.y);

        if (attrs) {
            attrs->clear();
            for (auto it = header.begin(); it != header.end(); ++it)
                if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) (*attrs)[it.name()] = s->value();
        }
        return img;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        fail_file(name, "cannot read EXR: {}", e.what());
    }
}

}  // namespace strandlab
