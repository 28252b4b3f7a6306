// The vertex list (issue 9 item 2): shade and the methods' per-vertex passes run on exactly
// the endpoints of the segments that may be drawn, culled and LOD-skipped vertices cost
// nothing, and the image is the same as shading every vertex.
#include <set>

#include "frame_fixture.h"
#include "shared/raster_math.h"
#include "pipeline/stages/vertex_list.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;

namespace {

// The listed vertices of model m, checking the arguments that dispatch over them.
std::set<uint32_t> listed(FrameRun& run, uint32_t m) {
    auto args = run.get<glm::uvec4>("vertex_list_args");
    auto list = run.get<uint32_t>("vertex_list");
    const ModelInfo& mi = run.renderer->setup().models[m];
    uint32_t n = args[m].w;
    EXPECT_LE(n, mi.vertex_count);
    EXPECT_EQ(args[m].x, (n + shader::VERTEX_LIST_GROUP - 1) / shader::VERTEX_LIST_GROUP);
    if (n) EXPECT_EQ(args[m].y * args[m].z, 1u);
    std::set<uint32_t> out;
    for (uint32_t k = 0; k < n; ++k) {
        EXPECT_LT(list[mi.first_vertex + k], mi.vertex_count);
        out.insert(list[mi.first_vertex + k]);
    }
    EXPECT_EQ(out.size(), n) << "a vertex is listed twice";
    return out;
}

// What the list must hold, from the segments forward (the shader looks backward): both
// ends of every segment that `drawn` accepts.
template <typename F>
std::set<uint32_t> endpoints(FrameRun& run, uint32_t m, F drawn) {
    auto flags = run.get<uint32_t>("vertex_flags");
    auto models = run.get<shader::ModelGpu>("models");
    const ModelInfo& mi = run.renderer->setup().models[m];
    uint32_t stride = std::max(models[m].draw.x, 1u);
    std::set<uint32_t> out;
    for (uint32_t s = 0; s < mi.vertex_count; ++s) {
        uint32_t f0 = flags[mi.first_vertex + s];
        uint32_t f1 = s + 1 < mi.vertex_count ? flags[mi.first_vertex + s + 1] : 0u;
        uint32_t span = shader::segment_span(stride, f0, f1);
        if (span == 0 || !drawn(s)) continue;
        out.insert(s);
        out.insert(s + span);
    }
    return out;
}

std::vector<std::string> culled_small() { return {"resolution=320,320", "effects=[\"occlusion-culling\"]"}; }

}  // namespace

TEST(VertexList, WithoutCullingItListsTheEndsOfEverySegment) {
    FrameRun run(scene_path("small.json"), {"resolution=128,128"});
    auto got = listed(run, 0);
    EXPECT_EQ(got, endpoints(run, 0, [](uint32_t) { return true; }));
    EXPECT_GT(got.size(), 1000u);
    auto names = run.renderer->graph().pass_names();
    EXPECT_NE(std::find(names.begin(), names.end(), "vertex_list"), names.end());
}

TEST(VertexList, TheLodStrideLeavesOutTheSkippedVertices) {
    FrameRun run(scene_path("small.json"),
                 {"resolution=128,128", "effects=[\"lod\"]", "lod={\"skip_distance\":0.5,\"tile_budget\":1e6}"});
    ASSERT_EQ(run.get<shader::ModelGpu>("models")[0].draw.x, 2u);
    auto got = listed(run, 0);
    EXPECT_EQ(got, endpoints(run, 0, [](uint32_t) { return true; }));
    const ModelInfo& mi = run.renderer->setup().models[0];
    // About half the vertices: the odd ones inside a strand are neither drawn nor shaded.
    EXPECT_LT(got.size(), mi.vertex_count * 6 / 10);
    EXPECT_GT(got.size(), mi.vertex_count * 4 / 10);
}

TEST(VertexList, WithCullingItListsOnlyTheVisibleSegmentsEnds) {
    FrameRun run(scene_path("small.json"), culled_small());
    auto bits = run.get<uint32_t>("segment_visible");
    const ModelInfo& mi = run.renderer->setup().models[0];
    // The bit layout of cull.comp.glsl, written out here: words from first/32 + model.
    auto visible = [&](uint32_t s) { return ((bits[mi.first_vertex / 32 + 0 + s / 32] >> (s % 32)) & 1u) != 0; };
    auto got = listed(run, 0);
    EXPECT_EQ(got, endpoints(run, 0, visible));
    auto all = endpoints(run, 0, [](uint32_t) { return true; });
    std::printf("listed %zu of %zu vertices\n", got.size(), all.size());
    EXPECT_LT(got.size(), all.size() * 9 / 10) << "the head should hide part of the groom";
    EXPECT_GT(got.size(), all.size() / 10);
}

TEST(VertexList, EveryVertexModeListsThePrefix) {
    RenderOptions opt;
    opt.every_vertex = true;
    FrameRun run(scene_path("small.json"), culled_small(), opt);
    const ModelInfo& mi = run.renderer->setup().models[0];
    EXPECT_EQ(listed(run, 0).size(), mi.vertex_count);
}

TEST(VertexList, ShadingOnlyTheListedVerticesKeepsTheImage) {
    // With culling, a method's lookup and shade on the visible vertices give the image that
    // every vertex gives: compose reads nothing else.
    for (const char* method : {"unshadowed", "volume-raymarch", "deep-opacity"}) {
        RenderOptions all;
        all.every_vertex = true;
        FrameRun a(scene_path("small.json"), culled_small(), {}, method);
        FrameRun b(scene_path("small.json"), culled_small(), all, method);
        Image ia = a.renderer->read_image(), ib = b.renderer->read_image();
        ASSERT_EQ(ia.data.size(), ib.data.size());
        double max_diff = 0, sum = 0;
        for (size_t i = 0; i < ia.data.size(); ++i) {
            max_diff = std::max<double>(max_diff, std::abs(ia.data[i] - ib.data[i]));
            sum += ib.data[i];
        }
        EXPECT_GT(sum, 1.0) << method << ": the hair should be lit";
        EXPECT_EQ(max_diff, 0.0) << method;
    }
}
