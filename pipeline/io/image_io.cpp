// PNG previews (stb_image_write) and PFM float images. A non-finite pixel is a renderer
// bug, so writers refuse it instead of quietly clamping it into a plausible picture.
#include "pipeline/io/image_io.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <system_error>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include "pipeline/core/error.h"

namespace strandlab {
namespace {

// IEC 61966-2-1 sRGB transfer curve (linear [0,1] -> encoded [0,1]).
float srgb_oetf(float v) {
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.f / 2.4f) - 0.055f;
}

void check_writable_image(const std::filesystem::path& file, const Image& img) {
    if (img.width <= 0 || img.height <= 0) fail_file(file.string(), "cannot write an empty image ({}x{})", img.width, img.height);
    if (img.channels != 1 && img.channels != 3 && img.channels != 4)
        fail_file(file.string(), "PNG output needs 1, 3 or 4 channels, the image has {}", img.channels);
    if (img.data.size() != img.pixel_count() * size_t(img.channels))
        fail_file(file.string(), "image data holds {} floats, expected {}", img.data.size(), img.pixel_count() * img.channels);
    for (size_t i = 0; i < img.data.size(); ++i) {
        if (!std::isfinite(img.data[i])) {
            const size_t p = i / size_t(img.channels);
            fail_file(file.string(), "pixel ({}, {}) channel {} is {}: refusing to write a non-finite image",
                      p % size_t(img.width), p / size_t(img.width), i % size_t(img.channels), img.data[i]);
        }
    }
}

uint8_t to_byte(float v) { return uint8_t(std::lround(std::clamp(v, 0.f, 1.f) * 255.f)); }

// Encodes to memory first so a failed write never leaves half a PNG behind.
void write_png_bytes(const std::filesystem::path& file, const Image& img, const std::vector<uint8_t>& bytes) {
    std::vector<unsigned char> encoded;
    auto sink = [](void* ctx, void* data, int size) {
        auto* out = static_cast<std::vector<unsigned char>*>(ctx);
        out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
    };
    if (!stbi_write_png_to_func(sink, &encoded, img.width, img.height, img.channels, bytes.data(), img.width * img.channels))
        fail_file(file.string(), "PNG encoding failed");
    std::ofstream out(file, std::ios::binary);
    if (!out) fail_file(file.string(), "cannot open for writing");
    out.write(reinterpret_cast<const char*>(encoded.data()), std::streamsize(encoded.size()));
    out.close();
    if (!out) fail_file(file.string(), "write failed");
}

uint32_t byteswap32(uint32_t v) {
    return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

}  // namespace

float tonemap_channel(float linear, float exposure_stops) {
    if (std::isnan(linear)) return linear;  // callers validate; never invent a value
    const float x = std::max(linear, 0.f) * std::exp2(exposure_stops);
    // ACES filmic fit, Narkowicz 2015: x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14). Written
    // divided by x^2 above 1 so huge (or infinite) inputs approach 2.51/2.43 instead of inf/inf.
    float y;
    if (x <= 1.f)
        y = (x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f);
    else {
        const float r = 1.f / x;
        y = (2.51f + 0.03f * r) / (2.43f + 0.59f * r + 0.14f * r * r);
    }
    return srgb_oetf(std::clamp(y, 0.f, 1.f));
}

void write_png(const std::filesystem::path& file, const Image& img, float exposure_stops) {
    check_writable_image(file, img);
    std::vector<uint8_t> bytes(img.data.size());
    const int colour = img.channels == 4 ? 3 : img.channels;  // alpha is coverage, not radiance
    for (size_t i = 0; i < img.data.size(); ++i) {
        const bool is_colour = int(i % size_t(img.channels)) < colour;
        bytes[i] = to_byte(is_colour ? tonemap_channel(img.data[i], exposure_stops) : img.data[i]);
    }
    write_png_bytes(file, img, bytes);
}

void write_png_display(const std::filesystem::path& file, const Image& img) {
    check_writable_image(file, img);
    std::vector<uint8_t> bytes(img.data.size());
    for (size_t i = 0; i < img.data.size(); ++i) bytes[i] = to_byte(img.data[i]);
    write_png_bytes(file, img, bytes);
}

// PFM (Netpbm float map): "PF" (RGB) or "Pf" (grey), width height, scale whose sign gives
// the byte order (negative = little-endian), then rows from the BOTTOM of the image up.
void write_pfm(const std::filesystem::path& file, const Image& img) {
    if (img.width <= 0 || img.height <= 0) fail_file(file.string(), "cannot write an empty image ({}x{})", img.width, img.height);
    if (img.channels != 1 && img.channels != 3)
        fail_file(file.string(), "PFM holds 1 or 3 channels, the image has {}", img.channels);
    if (img.data.size() != img.pixel_count() * size_t(img.channels))
        fail_file(file.string(), "image data holds {} floats, expected {}", img.data.size(), img.pixel_count() * img.channels);
    std::string out = fmt::format("{}\n{} {}\n-1.0\n", img.channels == 3 ? "PF" : "Pf", img.width, img.height);
    const size_t header = out.size();
    const size_t row = size_t(img.width) * img.channels;
    out.resize(header + img.data.size() * 4);
    char* dst = out.data() + header;
    for (int y = img.height - 1; y >= 0; --y) {
        for (size_t i = 0; i < row; ++i) {
            uint32_t bits = std::bit_cast<uint32_t>(img.data[size_t(y) * row + i]);
            if constexpr (std::endian::native == std::endian::big) bits = byteswap32(bits);
            std::memcpy(dst, &bits, 4);
            dst += 4;
        }
    }
    std::ofstream f(file, std::ios::binary);
    if (!f) fail_file(file.string(), "cannot open for writing");
    f.write(out.data(), std::streamsize(out.size()));
    f.close();
    if (!f) fail_file(file.string(), "write failed");
}

Image read_pfm(const std::filesystem::path& file) {
    const std::string name = file.string();
    std::ifstream f(file, std::ios::binary);
    if (!f) fail_file(name, "cannot open (missing or unreadable)");
    std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != 'F' && bytes[1] != 'f'))
        fail_file(name, "not a PFM file (expected 'PF' or 'Pf' magic)");
    const int channels = bytes[1] == 'F' ? 3 : 1;

    // Header: three whitespace-separated tokens after the magic, then exactly one whitespace byte.
    size_t pos = 2;
    auto token = [&](const char* what) {
        while (pos < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
        const size_t start = pos;
        while (pos < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
        if (start == pos || pos >= bytes.size()) fail_file(name, "truncated PFM header (missing {})", what);
        return bytes.substr(start, pos - start);
    };
    if (pos >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[pos]))) fail_file(name, "not a PFM file (bad magic)");
    const std::string ws = token("width"), hs = token("height"), ss = token("scale");
    ++pos;  // the single whitespace byte that ends the header
    auto to_int = [&](const std::string& s, const char* what) {
        size_t used = 0;
        long v = 0;
        try {
            v = std::stol(s, &used);
        } catch (const std::exception&) {
            fail_file(name, "PFM {} '{}' is not an integer", what, s);
        }
        if (used != s.size() || v <= 0 || v > (1 << 16)) fail_file(name, "PFM {} '{}' must be an integer in [1, 65536]", what, s);
        return int(v);
    };
    const int width = to_int(ws, "width"), height = to_int(hs, "height");
    double scale = 0;
    try {
        size_t used = 0;
        scale = std::stod(ss, &used);
        if (used != ss.size()) throw std::invalid_argument(ss);
    } catch (const std::exception&) {
        fail_file(name, "PFM scale '{}' is not a number", ss);
    }
    if (scale == 0 || !std::isfinite(scale)) fail_file(name, "PFM scale must be nonzero and finite, got {}", ss);
    const bool little = scale < 0;

    Image img(width, height, channels);
    const size_t expected = img.data.size() * 4, got = bytes.size() - pos;
    if (got < expected) fail_file(name, "truncated: {} bytes of pixel data, expected {} for {}x{}x{}", got, expected, width, height, channels);
    if (got > expected) fail_file(name, "{} trailing bytes after {}x{}x{} pixel data", got - expected, width, height, channels);
    const bool swap = little != (std::endian::native == std::endian::little);
    const size_t row = size_t(width) * channels;
    const char* src = bytes.data() + pos;
    for (int y = height - 1; y >= 0; --y) {
        for (size_t i = 0; i < row; ++i) {
            uint32_t bits;
            std::memcpy(&bits, src, 4);
            src += 4;
            if (swap) bits = byteswap32(bits);
            img.data[size_t(y) * row + i] = std::bit_cast<float>(bits);
        }
    }
    return img;
}

}  // namespace strandlab
