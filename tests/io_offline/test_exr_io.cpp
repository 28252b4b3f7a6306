#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "pipeline/core/error.h"
#include "pipeline/io/offline/exr_io.h"

using namespace strandlab;
namespace fs = std::filesystem;

namespace {
fs::path temp_file(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / "strandlab_test_exr_io";  // file names differ per test
    fs::create_directories(dir);
    return dir / name;
}

template <typename F>
void expect_file_error(const fs::path& file, F&& f) {
    try {
        f();
        FAIL() << "no error for " << file;
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(file.string(), 0), 0u) << e.what();
    }
}

Image pattern(int w, int h, int c) {
    Image img(w, h, c);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int k = 0; k < c; ++k) img.at(x, y, k) = std::sin(0.7f * x + 1.3f * y + 2.1f * k) * (1.f + 100.f * k);
    return img;
}
}  // namespace

TEST(Exr, FloatRoundTripIsExactWithAttributes) {
    const Image img = pattern(7, 5, 3);
    const ExrAttributes attrs = {{"spp", "256"}, {"seed", "17"}, {"scene_hash", "ab12"}, {"note", "with spaces, commas"}};
    const fs::path file = temp_file("float.exr");
    write_exr(file, img, attrs);
    ExrAttributes back_attrs;
    const Image back = read_exr(file, &back_attrs);
    EXPECT_EQ(back.width, 7);
    EXPECT_EQ(back.height, 5);
    EXPECT_EQ(back.channels, 3);
    ASSERT_EQ(back.data.size(), img.data.size());
    EXPECT_EQ(std::memcmp(back.data.data(), img.data.data(), img.data.size() * 4), 0);
    EXPECT_EQ(back_attrs, attrs);  // only our string attributes, none of the standard ones
}

TEST(Exr, HalfKeepsHalfPrecisionAndAlpha) {
    Image img = pattern(4, 6, 4);
    const fs::path file = temp_file("half.exr");
    write_exr(file, img, {}, /*half=*/true);
    const Image back = read_exr(file);
    ASSERT_EQ(back.channels, 4);  // RGBA in, RGBA out
    ASSERT_EQ(back.data.size(), img.data.size());
    bool any_rounded = false;
    for (size_t i = 0; i < img.data.size(); ++i) {
        EXPECT_NEAR(back.data[i], img.data[i], std::abs(img.data[i]) * 1e-3 + 1e-7) << i;  // 11-bit mantissa
        any_rounded = any_rounded || back.data[i] != img.data[i];
    }
    EXPECT_TRUE(any_rounded);  // it really was stored as half
}

TEST(Exr, ErrorsNameTheFile) {
    const fs::path missing = temp_file("missing.exr");
    fs::remove(missing);
    expect_file_error(missing, [&] { read_exr(missing); });

    const fs::path garbage = temp_file("garbage.exr");
    std::ofstream(garbage) << "this is not an EXR file";
    expect_file_error(garbage, [&] { read_exr(garbage); });

    // A truncated EXR (a real file cut in half).
    const fs::path good = temp_file("cut_source.exr"), cut = temp_file("cut.exr");
    write_exr(good, pattern(64, 64, 3));
    std::string bytes;
    {
        std::ifstream f(good, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    }
    std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() / 2));
    expect_file_error(cut, [&] { read_exr(cut); });

    const fs::path out = temp_file("bad.exr");
    expect_file_error(out, [&] { write_exr(out, Image(2, 2, 2)); });
    expect_file_error(out, [&] { write_exr(out, Image(2, 2, 3), {{"compression", "none"}}); });  // reserved
    Image bright(2, 2, 3);
    bright.at(1, 1, 0) = 1e6f;  // beyond half's 65504: refuse rather than store inf
    expect_file_error(out, [&] { write_exr(out, bright, {}, /*half=*/true); });
    write_exr(out, bright);  // float is fine
    EXPECT_EQ(read_exr(out).at(1, 1, 0), 1e6f);
    const fs::path nodir = "/nonexistent_dir/out.exr";
    expect_file_error(nodir, [&] { write_exr(nodir, Image(2, 2, 3)); });
}
