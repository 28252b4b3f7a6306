// Atlas overflow: tiles downscale so the atlas bounds the rasterization; the composition
// samples a downscaled atlas stochastically (Poisson disk) and stays close to the full one.
#include <cmath>

#include "raster_compare.h"
#include "shared/compose_math.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;

namespace {
double rel_mse(const Image& a, const Image& b) {
    double s = 0;
    for (size_t i = 0; i < a.data.size(); ++i) s += std::pow(a.data[i] - b.data[i], 2) / (std::pow(b.data[i], 2) + 0.01);
    return s / a.data.size();
}
}  // namespace

TEST(Overflow, DownscaledRenderStaysCloseToTheFullOne) {
    FrameRun full(scene_path("small.json"), {"resolution=256,256"});
    RenderOptions opt;
    opt.atlas_tiles = 12;
    FrameRun down(scene_path("small.json"), {"resolution=256,256"}, opt);
    auto models = down.get<shader::ModelAtlasGpu>("model_atlas");
    ASSERT_GE(models[0].atlas.y, 1u);
    Image a = down.renderer->read_image(), b = full.renderer->read_image();
    double e = rel_mse(a, b);
    std::printf("relMSE downscaled (shift %u) vs full: %g\n", models[0].atlas.y, e);
    EXPECT_LT(e, 0.01);
    EXPECT_GT(e, 0.0);  // it is a different image
    // The stochastic sampling matches the CPU compositor exactly.
    auto c = strandlab::test::compare(down, 2);
    EXPECT_EQ(c.layer_mismatches, 0u);
    EXPECT_LT(c.max_image_diff, 1e-3);
}

TEST(Overflow, PoissonSamplingPicksNeighboursInsideTheFootprint) {
    uint32_t moved = 0;
    std::vector<uint32_t> used(shader::POISSON_COUNT, 0);
    for (uint32_t y = 0; y < 64; ++y)
        for (uint32_t x = 0; x < 64; ++x) {
            glm::uvec2 q = shader::overflow_sample({x, y}, 1, {0, 0}, {1000, 1000});
            glm::uvec2 plain(x >> 1, y >> 1);
            // Within one downscaled pixel of the plain one.
            ASSERT_LE(std::abs(int(q.x) - int(plain.x)), 1);
            ASSERT_LE(std::abs(int(q.y) - int(plain.y)), 1);
            moved += q != plain;
            ++used[shader::pixel_hash(x, y) % shader::POISSON_COUNT];
            // Never outside the allowed rectangle.
            glm::uvec2 r = shader::overflow_sample({x, y}, 1, plain, plain);
            ASSERT_EQ(r, plain);
        }
    EXPECT_GT(moved, 64u * 64u / 5);
    EXPECT_LT(moved, 64u * 64u * 4 / 5);
    for (uint32_t u : used) EXPECT_GT(u, 64u * 64u / 32);  // every offset is used
    EXPECT_EQ(shader::overflow_sample({13, 7}, 0, {0, 0}, {100, 100}), glm::uvec2(13, 7));
}

TEST(Overflow, RasterWritesOnlyInsideAllocatedTiles) {
    RenderOptions opt;
    opt.atlas_tiles = 20;
    FrameRun run(scene_path("small.json"), {"resolution=256,256"}, opt);
    auto models = run.get<shader::ModelAtlasGpu>("model_atlas");
    auto atlas = run.get<uint32_t>("atlas");
    uint32_t ap = run.renderer->setup().atlas_pixels;
    ASSERT_EQ(ap, 20u * shader::ATLAS_TILE * shader::ATLAS_TILE);
    ASSERT_GE(models[0].atlas.y, 1u) << "expected a downscale";
    uint32_t used = 0;
    for (size_t m = 0; m < run.renderer->setup().models.size(); ++m)
        if (models[m].atlas.z) used = std::max(used, models[m].atlas.x + models[m].tile_rect.z * models[m].tile_rect.w);
    ASSERT_LT(used, 20u) << "no free tile left to check";
    size_t written = 0;
    for (uint32_t p = used * shader::ATLAS_TILE * shader::ATLAS_TILE; p < ap; ++p) {
        for (uint32_t k = 0; k < shader::ATLAS_LAYERS; ++k) ASSERT_EQ(atlas[size_t(k) * ap + p], shader::PAYLOAD_EMPTY);
        ASSERT_EQ(atlas[size_t(shader::ATLAS_LAYERS) * ap + p], 0u);
    }
    for (uint32_t p = 0; p < used * shader::ATLAS_TILE * shader::ATLAS_TILE; ++p) written += atlas[p] != shader::PAYLOAD_EMPTY;
    EXPECT_GT(written, 500u);
}
