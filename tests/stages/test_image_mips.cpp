// 3D images with mip levels (the density atlas's cones read them): each level is the mean of
// the 2x2x2 texels above it, the image's bytes count every level, and an extent that does not
// halve exactly into its levels is refused.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/gpu/buffer.h"
#include "pipeline/gpu/context.h"

using namespace strandlab;

namespace {
std::vector<float> floats(const std::vector<uint8_t>& bytes) {
    std::vector<float> f(bytes.size() / 4);
    std::memcpy(f.data(), bytes.data(), f.size() * 4);
    return f;
}
}  // namespace

TEST(ImageMips, EachLevelIsTheMeanOfTheEightTexelsAboveIt) {
    gpu::Context ctx({"", true});
    const VkExtent3D e{8, 12, 16};  // unequal sides: the index order matters
    gpu::Buffer img = gpu::create_image3d(ctx, e, VK_FORMAT_R32_SFLOAT, 4, "mips", 3);
    EXPECT_EQ(img.size, (8u * 12 * 16 + 4 * 6 * 8 + 2 * 3 * 4) * 4) << "every level's bytes";
    std::vector<float> level0(size_t(e.width) * e.height * e.depth);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.f, 10.f);
    for (float& v : level0) v = u(rng);
    gpu::Buffer src = gpu::create_buffer(ctx, level0.size() * 4, "src");
    gpu::upload(ctx, src, level0);
    gpu::submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
        VkBufferImageCopy c{};
        c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        c.imageExtent = e;
        gpu::copy_buffer_to_image(cmd, src, img, {c});
        gpu::generate_mips(cmd, img);
    });
    std::vector<float> above = level0;
    for (uint32_t l = 1; l < 3; ++l) {
        const uint32_t w = e.width >> l, h = e.height >> l, d = e.depth >> l;
        std::vector<float> want(size_t(w) * h * d, 0.f);
        for (uint32_t z = 0; z < d; ++z)
            for (uint32_t y = 0; y < h; ++y)
                for (uint32_t x = 0; x < w; ++x) {
                    float s = 0.f;
                    for (int k = 0; k < 8; ++k)
                        s += above[(2 * x + (k & 1)) + size_t(2 * w) * ((2 * y + ((k >> 1) & 1)) + size_t(2 * h) * (2 * z + (k >> 2)))];
                    want[x + size_t(w) * (y + size_t(h) * z)] = s / 8.f;
                }
        std::vector<float> got = floats(gpu::download_image_level(ctx, img, l, 4));
        ASSERT_EQ(got.size(), want.size()) << "level " << l;
        for (size_t i = 0; i < got.size(); ++i) ASSERT_NEAR(got[i], want[i], 1e-4f * want[i] + 1e-5f) << "level " << l << ", texel " << i;
        above = got;
    }
    // Level 0 is left as it was.
    std::vector<float> got0 = floats(gpu::download_image_level(ctx, img, 0, 4));
    EXPECT_EQ(got0, level0);
    EXPECT_THROW(gpu::download_image_level(ctx, img, 3, 4), Error);
    gpu::destroy_buffer(ctx, src);
    gpu::destroy_buffer(ctx, img);
    EXPECT_EQ(ctx.validation_messages.load(), 0);
}

TEST(ImageMips, AnExtentThatDoesNotHalveIntoItsLevelsIsRefused) {
    gpu::Context ctx({"", true});
    EXPECT_THROW(gpu::create_image3d(ctx, {6, 8, 8}, VK_FORMAT_R32_SFLOAT, 4, "odd", 3), Error);  // 6 / 4
    EXPECT_THROW(gpu::create_image3d(ctx, {8, 8, 8}, VK_FORMAT_R32_SFLOAT, 4, "none", 0), Error);
    gpu::Buffer ok = gpu::create_image3d(ctx, {4, 8, 8}, VK_FORMAT_R32_SFLOAT, 4, "ok", 3);
    EXPECT_EQ(ok.mip_levels, 3u);
    gpu::destroy_buffer(ctx, ok);
    EXPECT_EQ(ctx.validation_messages.load(), 0);
}
