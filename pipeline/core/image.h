// A linear float image, row-major from the top-left, `channels` floats per pixel (3 = RGB, 4 = RGBA).
#pragma once
#include <cstddef>
#include <vector>

namespace strandlab {

struct Image {
    int width = 0, height = 0, channels = 3;
    std::vector<float> data;

    Image() = default;
    Image(int w, int h, int c = 3) : width(w), height(h), channels(c), data(size_t(w) * h * c, 0.f) {}
    float& at(int x, int y, int c) { return data[(size_t(y) * width + x) * channels + c]; }
    float at(int x, int y, int c) const { return data[(size_t(y) * width + x) * channels + c]; }
    size_t pixel_count() const { return size_t(width) * height; }
};

}  // namespace strandlab
