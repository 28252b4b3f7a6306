#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

// Decoder for reading our PNGs back; static so it cannot clash with any other copy.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "pipeline/core/error.h"
#include "pipeline/io/image_io.h"

using namespace strandlab;
namespace fs = std::filesystem;

namespace {
fs::path temp_file(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / "strandlab_test_image_io";  // file names differ per test
    fs::create_directories(dir);
    return dir / name;
}

std::string read_bytes(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path& p, const std::string& s) {
    std::ofstream f(p, std::ios::binary);
    f.write(s.data(), std::streamsize(s.size()));
}

// Expects an Error whose message starts with the file name.
template <typename F>
void expect_file_error(const fs::path& file, F&& f) {
    try {
        f();
        FAIL() << "no error for " << file;
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(file.string(), 0), 0u) << e.what();
    }
}

Image gradient(int w, int h, int c) {
    Image img(w, h, c);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int k = 0; k < c; ++k) img.at(x, y, k) = 0.1f * x + 0.37f * y + 0.013f * k - 0.2f;
    return img;
}
}  // namespace

TEST(Tonemap, KnownValues) {
    EXPECT_FLOAT_EQ(tonemap_channel(0.f), 0.f);
    EXPECT_FLOAT_EQ(tonemap_channel(-3.f), 0.f);  // negative radiance clamps to black
    // x = 1: ACES fit 2.54 / 3.16, then the sRGB curve.
    const double aces1 = 2.54 / 3.16, srgb1 = 1.055 * std::pow(aces1, 1 / 2.4) - 0.055;
    EXPECT_NEAR(tonemap_channel(1.f), srgb1, 1e-5);
    // Dark values: ACES ~ 0.03x/0.14 there, then the linear sRGB toe 12.92x.
    EXPECT_NEAR(tonemap_channel(1e-5f), 12.92 * (1e-5 * 0.03 + 2.51e-10) / (1e-5 * 0.59 + 0.14), 1e-8);
    // Exposure: +1 stop on 0.5 is 1.0.
    EXPECT_FLOAT_EQ(tonemap_channel(0.5f, 1.f), tonemap_channel(1.f));
    // Saturates to white, also for huge and infinite inputs (no inf/inf).
    EXPECT_FLOAT_EQ(tonemap_channel(1e30f), 1.f);
    EXPECT_FLOAT_EQ(tonemap_channel(std::numeric_limits<float>::infinity()), 1.f);
    EXPECT_TRUE(std::isnan(tonemap_channel(std::nanf(""))));
}

TEST(Tonemap, MonotonicAndBounded) {
    float prev = -1.f;
    for (float x = 0.f; x < 50.f; x = x * 1.1f + 1e-4f) {
        const float y = tonemap_channel(x);
        EXPECT_GE(y, prev) << x;
        EXPECT_GE(y, 0.f);
        EXPECT_LE(y, 1.f);
        prev = y;
    }
}

TEST(Png, WritesTonemappedPixels) {
    Image img(3, 2, 3);
    img.at(0, 0, 0) = 1.f;   // red
    img.at(1, 0, 1) = 0.5f;  // green half
    img.at(2, 1, 2) = 100.f;
    const fs::path file = temp_file("tm.png");
    write_png(file, img);
    int w, h, n;
    unsigned char* px = stbi_load(file.string().c_str(), &w, &h, &n, 0);
    ASSERT_NE(px, nullptr);
    EXPECT_EQ(w, 3);
    EXPECT_EQ(h, 2);
    EXPECT_EQ(n, 3);
    EXPECT_EQ(px[0], std::lround(tonemap_channel(1.f) * 255));
    EXPECT_EQ(px[1], 0);
    EXPECT_EQ(px[3 + 1], std::lround(tonemap_channel(0.5f) * 255));
    EXPECT_EQ(px[(1 * 3 + 2) * 3 + 2], 255);
    stbi_image_free(px);
}

TEST(Png, DisplayClampsAndKeepsAlpha) {
    Image img(2, 1, 4);
    img.at(0, 0, 0) = 0.5f;
    img.at(0, 0, 1) = 2.f;
    img.at(0, 0, 2) = -1.f;
    img.at(0, 0, 3) = 1.f;
    img.at(1, 0, 3) = 0.25f;
    const fs::path file = temp_file("display.png");
    write_png_display(file, img);
    int w, h, n;
    unsigned char* px = stbi_load(file.string().c_str(), &w, &h, &n, 0);
    ASSERT_NE(px, nullptr);
    ASSERT_EQ(n, 4);
    EXPECT_EQ(px[0], 128);
    EXPECT_EQ(px[1], 255);
    EXPECT_EQ(px[2], 0);
    EXPECT_EQ(px[3], 255);
    EXPECT_EQ(px[7], 64);
    stbi_image_free(px);
}

TEST(Png, NonFiniteIsAnErrorNamingTheFile) {
    Image img(4, 4, 3);
    img.at(2, 3, 1) = std::nanf("");
    const fs::path file = temp_file("nan.png");
    fs::remove(file);
    expect_file_error(file, [&] { write_png(file, img); });
    EXPECT_FALSE(fs::exists(file));  // nothing half-written
    img.at(2, 3, 1) = std::numeric_limits<float>::infinity();
    expect_file_error(file, [&] { write_png_display(file, img); });
    expect_file_error(file, [&] { write_png(file, Image(2, 2, 2)); });  // 2 channels unsupported
    expect_file_error(fs::path("/nonexistent_dir/x.png"), [&] { write_png("/nonexistent_dir/x.png", Image(2, 2, 3)); });
}

TEST(Pfm, RoundTripIsExact) {
    for (int c : {1, 3}) {
        Image img = gradient(5, 3, c);
        img.at(1, 2, 0) = -0.f;
        img.at(4, 0, c - 1) = 1e-38f;
        const fs::path file = temp_file("rt" + std::to_string(c) + ".pfm");
        write_pfm(file, img);
        const Image back = read_pfm(file);
        EXPECT_EQ(back.width, 5);
        EXPECT_EQ(back.height, 3);
        EXPECT_EQ(back.channels, c);
        ASSERT_EQ(back.data.size(), img.data.size());
        EXPECT_EQ(std::memcmp(back.data.data(), img.data.data(), img.data.size() * 4), 0);
    }
}

TEST(Pfm, LayoutFollowsTheSpec) {
    Image img(2, 2, 3);
    img.at(0, 0, 0) = 1.f;  // top-left
    img.at(0, 1, 0) = 2.f;  // bottom-left
    const fs::path file = temp_file("layout.pfm");
    write_pfm(file, img);
    const std::string bytes = read_bytes(file);
    const std::string header = "PF\n2 2\n-1.0\n";
    ASSERT_EQ(bytes.size(), header.size() + 2 * 2 * 3 * 4);
    EXPECT_EQ(bytes.substr(0, header.size()), header);
    float first;  // little-endian host: the first float stored is the bottom-left pixel's red
    std::memcpy(&first, bytes.data() + header.size(), 4);
    EXPECT_EQ(first, 2.f);
    float top;
    std::memcpy(&top, bytes.data() + header.size() + 2 * 3 * 4, 4);
    EXPECT_EQ(top, 1.f);
}

TEST(Pfm, ReadsBigEndianFiles) {
    // Positive scale = big-endian; single-channel 1x2 image, bottom row first.
    std::string data = "Pf\n1 2\n1.0\n";
    const unsigned char bottom[4] = {0x40, 0x40, 0x00, 0x00};  // 3.0f
    const unsigned char top[4] = {0x3f, 0x80, 0x00, 0x00};     // 1.0f
    data.append(reinterpret_cast<const char*>(bottom), 4);
    data.append(reinterpret_cast<const char*>(top), 4);
    const fs::path file = temp_file("be.pfm");
    write_bytes(file, data);
    const Image img = read_pfm(file);
    ASSERT_EQ(img.channels, 1);
    EXPECT_EQ(img.at(0, 0, 0), 1.f);
    EXPECT_EQ(img.at(0, 1, 0), 3.f);
}

TEST(Pfm, BadFilesAreErrorsNamingTheFile) {
    const fs::path good = temp_file("good.pfm");
    write_pfm(good, gradient(4, 4, 3));
    const std::string bytes = read_bytes(good);

    const fs::path truncated = temp_file("truncated.pfm");
    write_bytes(truncated, bytes.substr(0, bytes.size() - 5));
    expect_file_error(truncated, [&] { read_pfm(truncated); });

    const fs::path trailing = temp_file("trailing.pfm");
    write_bytes(trailing, bytes + "xx");
    expect_file_error(trailing, [&] { read_pfm(trailing); });

    const fs::path magic = temp_file("magic.pfm");
    write_bytes(magic, "P6\n4 4\n255\n" + std::string(48, '\0'));
    expect_file_error(magic, [&] { read_pfm(magic); });

    const fs::path dims = temp_file("dims.pfm");
    write_bytes(dims, "PF\n-4 4\n-1.0\n" + std::string(192, '\0'));
    expect_file_error(dims, [&] { read_pfm(dims); });

    const fs::path scale = temp_file("scale.pfm");
    write_bytes(scale, "PF\n4 4\n0\n" + std::string(192, '\0'));
    expect_file_error(scale, [&] { read_pfm(scale); });

    const fs::path header_only = temp_file("header_only.pfm");
    write_bytes(header_only, "PF\n4 4");
    expect_file_error(header_only, [&] { read_pfm(header_only); });

    const fs::path missing = temp_file("missing.pfm");
    fs::remove(missing);
    expect_file_error(missing, [&] { read_pfm(missing); });

    expect_file_error(good, [&] { write_pfm(good, Image(2, 2, 4)); });  // PFM has no alpha
}
