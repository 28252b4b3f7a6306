// The GPU rasterizer and compositor against the plain CPU ones: payload layers exact,
// additive coverage within a stated tolerance, composed image within float noise.
#include "frame_fixture.h"
#include "pipeline/stages/cpu_compose.h"
#include "pipeline/stages/cpu_raster.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;

namespace {

struct Comparison {
    size_t layer_mismatches = 0, layer_entries = 0;
    uint32_t max_coverage_diff = 0;
    size_t covered_pixels = 0;
    double max_image_diff = 0;
};

Comparison compare(FrameRun& run, uint32_t alpha_degree) {
    auto models = run.get<shader::ModelGpu>("models");
    models.resize(run.renderer->setup().models.size());
    auto clip = run.get<shader::ClipVertex>("clip_vertices");
    auto flags = run.get<uint32_t>("vertex_flags");
    auto depth = run.get<float>("mesh_depth");
    auto gpu_atlas = run.get<uint32_t>("atlas");
    const auto& setup = run.renderer->setup();
    CpuAtlas cpu = cpu_raster({setup.resolution, setup.atlas_pixels, &models, &clip, &flags, &depth});
    Comparison c;
    const uint32_t ap = setup.atlas_pixels;
    for (size_t i = 0; i < size_t(shader::ATLAS_LAYERS) * ap; ++i) {
        if (cpu.layers[i] != shader::PAYLOAD_EMPTY) ++c.layer_entries;
        if (cpu.layers[i] != gpu_atlas[i]) ++c.layer_mismatches;
    }
    for (uint32_t p = 0; p < ap; ++p) {
        uint32_t g = gpu_atlas[size_t(shader::ATLAS_LAYERS) * ap + p], h = cpu.coverage[p];
        c.max_coverage_diff = std::max(c.max_coverage_diff, g > h ? g - h : h - g);
        if (h) ++c.covered_pixels;
    }
    auto shaded = run.get<glm::vec4>("shaded");
    auto mesh_color = run.get<glm::vec4>("mesh_color");
    Image cimg = cpu_compose({setup.resolution, alpha_degree, &models, &clip, &shaded, &mesh_color, &cpu});
    Image gimg = run.renderer->read_image();
    for (size_t i = 0; i < gimg.data.size(); ++i)
        c.max_image_diff = std::max(c.max_image_diff,
                                    double(std::abs(gimg.data[i] - cimg.data[i])) / (1.0 + std::abs(cimg.data[i])));
    return c;
}

// Coverage is float per fragment, rounded to 1/4096 before the atomic add; CPU and GPU may
// round a fragment differently by one unit, so a pixel may differ by a few units.
constexpr uint32_t kCoverageTolerance = 8;  // 8/4096 ~ 0.002 of a pixel

}  // namespace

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
    auto models = run.get<shader::ModelGpu>("models");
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
