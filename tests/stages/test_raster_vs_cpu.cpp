// The GPU rasterizer and compositor against the plain CPU ones: payload layers exact,
// additive coverage within a stated tolerance, composed image within float noise.
#include "raster_compare.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;
using strandlab::test::compare;
using strandlab::test::Comparison;
using strandlab::test::kCoverageTolerance;


TEST(RasterVsCpu, PayloadLayersExactCoverageClose) {
    FrameRun run(scene_path("small.json"), {"resolution=192,160"});
    Comparison c = compare(run, 2);
    std::printf("entries %zu covered %zu max coverage diff %u image diff %g\n", c.layer_entries, c.covered_pixels,
                c.max_coverage_diff, c.max_image_diff);
    EXPECT_GT(c.layer_entries, 3000u);
    EXPECT_GT(c.covered_pixels, 1000u);
    EXPECT_EQ(c.layer_mismatches, 0u);
    EXPECT_LE(c.max_coverage_diff, kCoverageTolerance);
    EXPECT_LT(c.max_image_diff, 1e-3);
}

TEST(RasterVsCpu, QuinticAlphaFitAlsoMatches) {
    RenderOptions opt;
    opt.alpha_degree = 5;
    FrameRun run(scene_path("small.json"), {"resolution=128,128"}, opt);
    Comparison c = compare(run, 5);
    EXPECT_EQ(c.layer_mismatches, 0u);
    EXPECT_LT(c.max_image_diff, 1e-3);
}

TEST(RasterVsCpu, DownscaledAtlasOnOverflowMatches) {
    // An atlas too small for the model at full resolution forces downscaled tiles.
    RenderOptions opt;
    opt.atlas_tiles = 12;
    FrameRun run(scene_path("small.json"), {"resolution=256,256"}, opt);
    auto models = run.get<shader::ModelAtlasGpu>("model_atlas");
    EXPECT_GE(models[0].atlas.y, 1u) << "expected a downscale shift";
    EXPECT_EQ(models[0].atlas.z, 1u);
    EXPECT_LE(models[0].tile_rect.z * models[0].tile_rect.w, 12u);
    Comparison c = compare(run, 2);
    EXPECT_GT(c.layer_entries, 500u);
    EXPECT_EQ(c.layer_mismatches, 0u);
    EXPECT_LE(c.max_coverage_diff, kCoverageTolerance);
    EXPECT_LT(c.max_image_diff, 1e-3);
}

TEST(RasterVsCpu, CloseAndFarCamerasMatch) {
    // 10-bit depth renormalized to the model's bounds: extreme camera distances.
    for (const char* pos : {"camera.position=[0.0,1.55,0.25]", "camera.position=[0.0,1.5,12.0]"}) {
        FrameRun run(scene_path("small.json"), {"resolution=128,128", pos});
        Comparison c = compare(run, 2);
        EXPECT_GT(c.layer_entries, 20u) << pos;
        EXPECT_EQ(c.layer_mismatches, 0u) << pos;
        EXPECT_LE(c.max_coverage_diff, kCoverageTolerance) << pos;
        EXPECT_LT(c.max_image_diff, 1e-3) << pos;
        Image img = run.renderer->read_image();
        for (float v : img.data) ASSERT_TRUE(std::isfinite(v)) << pos;
    }
}
