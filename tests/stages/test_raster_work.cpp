// raster_work, the CPU count of the rasterizer's pixel tests (pipeline/stages/raster_work.h):
// the column exits test fewer pixels and find the same hits, the plain loop tests every pixel
// of the boxes, and a warp's steps are its busiest lane's.
#include "raster_compare.h"

#include "pipeline/core/error.h"
#include "pipeline/stages/raster.h"
#include "pipeline/stages/raster_work.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;

TEST(RasterWork, ColumnExitsTestFewerPixelsAndFindTheSameHits) {
    FrameRun run(scene_path("small.json"), {"resolution=192,160"});
    const CpuRasterFrame inputs = test::read_raster_inputs(run);
    const auto& models = inputs.models;
    CpuRasterInput in = inputs.input(true);
    std::vector<std::vector<uint32_t>> lists(models.size());
    for (size_t m = 0; m < models.size(); ++m)
        for (uint32_t s = 0; s < models[m].vertices.y; ++s) lists[m].push_back(s);  // every segment, in order

    const RasterWork all = raster_work(in, lists, 0, 32), exit1 = raster_work(in, lists, 1, 32),
                     exit2 = raster_work(in, lists, 2, 32), spans = raster_work(in, lists, 3, 32);
    ASSERT_GT(all.segments, 1000u);
    EXPECT_EQ(exit1.segments, all.segments);
    EXPECT_EQ(exit2.segments, all.segments);
    // The exits skip misses only.
    EXPECT_GT(all.hits, all.segments);
    EXPECT_EQ(exit1.hits, all.hits);
    EXPECT_EQ(exit2.hits, all.hits);
    EXPECT_LT(exit1.tests, all.tests);
    EXPECT_LT(exit2.tests, exit1.tests);
    EXPECT_GE(exit2.tests, exit2.hits);
    // The exact spans step the hits and the columns without.
    EXPECT_EQ(spans.hits, all.hits);
    EXPECT_GE(spans.tests, spans.hits);
    EXPECT_LT(spans.tests, exit2.tests);
    EXPECT_LT(spans.tests - spans.hits, exit2.tests - exit2.hits) << "fewer steps without a hit";
    // The 64-bit rule tests the same boxes as the 32-bit one without an exit.
    CpuRasterInput in64 = in;
    in64.rule32 = false;
    const RasterWork all64 = raster_work(in64, lists, 0, 32);
    EXPECT_EQ(all64.tests, all.tests);
    EXPECT_EQ(all64.hits, all.hits);
    // A warp steps as long as its busiest lane: one lane a warp is always busy, 32 are not.
    const RasterWork single = raster_work(in, lists, 2, 1);
    EXPECT_EQ(single.lane_steps, single.tests);
    EXPECT_GE(exit2.lane_steps, exit2.tests);
    EXPECT_LT(exit2.busy(), 1.0);
    EXPECT_GT(exit2.busy(), 0.0);
    std::printf("small.json at 192x160: %.2f pixel tests a segment (%.2f with the column exit, %.2f with the lead skip, "
                "%.2f steps with exact spans), %.2f hits; warps of 32 busy %.0f%% of their steps (%.0f%% with exact spans)\n",
                double(all.tests) / double(all.segments), double(exit1.tests) / double(all.segments),
                double(exit2.tests) / double(all.segments), double(spans.tests) / double(all.segments),
                double(all.hits) / double(all.segments), 100.0 * exit2.busy(), 100.0 * spans.busy());
    EXPECT_THROW(raster_work(in64, lists, 1, 32), Error);  // the exits need the 32-bit rule
}
