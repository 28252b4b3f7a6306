// Transient aliasing (pipeline/stages/transient_alias.h, issue 9 item 6): the placement of
// buffers by lifetime, the lifetimes the compiled graph gives, the refusal of a transient read
// before it is made, and frames that are the same to the bit with and without shared memory
// while the render data shrinks.
#include <gtest/gtest.h>

#include <map>
#include <numeric>

#include "pipeline/core/error.h"
#include "pipeline/graph.h"
#include "pipeline/stages/transient_alias.h"
#include "stages/fake_pass.h"
#include "stages/frame_fixture.h"

using namespace strandlab;
using namespace strandlab::test;

namespace {

std::map<std::string, VkDeviceSize> offsets(const AliasPlan& p) {
    std::map<std::string, VkDeviceSize> out;
    for (auto& t : p.placements) out[t.use.name] = t.offset;
    return out;
}

// Whether any two placements alive at once share a byte.
bool clashes(const AliasPlan& p) {
    for (auto& a : p.placements)
        for (auto& b : p.placements)
            if (&a != &b && a.use.first <= b.use.last && b.use.first <= a.use.last && a.offset < b.offset + b.use.bytes &&
                b.offset < a.offset + a.use.bytes)
                return true;
    return false;
}

using test::FakePass;

}  // namespace

TEST(TransientAlias, BuffersDeadBeforeOthersStartShareTheirBytes) {
    // The hero frame's shape: lists live from cull (1) to raster (3), shaded from shade (4) on.
    const AliasPlan p = plan_transient_aliasing({{"cull_list", 1000, 1, 2},
                                                 {"segment_bucket", 1000, 1, 2},
                                                 {"raster_list", 1000, 2, 3},
                                                 {"shaded", 3000, 4, 5},
                                                 {"vertex_list", 1000, 3, 4}},
                                                256);
    EXPECT_FALSE(clashes(p));
    const auto at = offsets(p);
    // shaded (largest) first at 0; the lists, which die before it starts, reuse its bytes where
    // vertex_list (alive with both raster_list and shaded) does not sit.
    EXPECT_EQ(at.at("shaded"), 0u);
    for (auto& [name, offset] : at) EXPECT_EQ(offset % 256, 0u) << name;
    EXPECT_EQ(p.heap_bytes, 4096u);  // shaded's 3072 (aligned) + vertex_list's 1024
    EXPECT_LT(p.heap_bytes, 1024u * 3 + 3072u + 1024u);

    // Lifetimes that meet in one pass overlap (it may read one and write the other).
    const AliasPlan meet = plan_transient_aliasing({{"a", 512, 0, 2}, {"b", 512, 2, 3}}, 256);
    EXPECT_NE(offsets(meet).at("a"), offsets(meet).at("b"));
    EXPECT_EQ(meet.heap_bytes, 1024u);
    const AliasPlan apart = plan_transient_aliasing({{"a", 512, 0, 1}, {"b", 512, 2, 3}}, 256);
    EXPECT_EQ(apart.heap_bytes, 512u);

    // A small buffer fits the hole a dead one left between two live ones; sizes round up to
    // the alignment (d's 100 bytes take 256).
    const AliasPlan hole =
        plan_transient_aliasing({{"a", 1024, 0, 9}, {"b", 1000, 0, 1}, {"c", 512, 0, 9}, {"d", 100, 2, 3}}, 256);
    EXPECT_FALSE(clashes(hole));
    EXPECT_EQ(offsets(hole).at("b"), 1024u);
    EXPECT_EQ(offsets(hole).at("c"), 2048u);
    EXPECT_EQ(offsets(hole).at("d"), 1024u);  // b's bytes, free after pass 1
    EXPECT_EQ(hole.heap_bytes, 2560u);

    // The same plan whatever the order the uses come in.
    const AliasPlan again = plan_transient_aliasing({{"vertex_list", 1000, 3, 4},
                                                     {"shaded", 3000, 4, 5},
                                                     {"raster_list", 1000, 2, 3},
                                                     {"segment_bucket", 1000, 1, 2},
                                                     {"cull_list", 1000, 1, 2}},
                                                    256);
    EXPECT_EQ(offsets(again), at);
    EXPECT_THROW(plan_transient_aliasing({{"x", 16, 3, 1}}, 256), Error);
}

TEST(TransientAlias, LifetimesComeFromTheCompiledOrderAndATransientMustBeMadeFirst) {
    gpu::Context ctx({"", true});
    Resources res(ctx);
    for (const char* n : {"in", "list", "out", "late"}) res.create(n, 64);
    res.mark_transient("list");
    res.mark_transient("late");
    PassGraph g;
    g.add(std::make_unique<FakePass>(ctx, "use", std::vector<std::string>{"list"}, std::vector<std::string>{"late"}));
    g.add(std::make_unique<FakePass>(ctx, "make", std::vector<std::string>{"in"}, std::vector<std::string>{"list"}));
    g.add(std::make_unique<FakePass>(ctx, "end", std::vector<std::string>{"late"}, std::vector<std::string>{"out"}));
    g.compile({"out"});
    const auto uses = g.transient_uses(res);
    ASSERT_EQ(uses.size(), 2u);
    EXPECT_EQ(uses[0].name, "late");
    EXPECT_EQ(uses[0].first, 1u);  // make, use, end
    EXPECT_EQ(uses[0].last, 2u);
    EXPECT_EQ(uses[1].name, "list");
    EXPECT_EQ(uses[1].first, 0u);
    EXPECT_EQ(uses[1].last, 1u);
    EXPECT_EQ(uses[1].bytes, 64u);

    // A transient whose first pass reads it (its bytes would be another buffer's): refused.
    Resources bad(ctx);
    for (const char* n : {"frame", "cull_state"}) bad.create(n, 64);
    bad.mark_transient("cull_state");
    PassGraph h;
    h.add(std::make_unique<FakePass>(ctx, "accumulate", std::vector<std::string>{}, std::vector<std::string>{}, true));
    h.compile({"cull_state"});
    try {
        h.transient_uses(bad);
        FAIL() << "a transient read before it is made was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("'cull_state'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("'accumulate'"), std::string::npos) << e.what();
    }
    EXPECT_THROW(bad.mark_transient("never_created"), Error);
}

TEST(TransientAlias, SharedMemoryGivesTheSameFramesToTheBitWithLessRenderData) {
    // Culling (the lists) and LOD, over three frames of a simulated scene, with a method whose
    // per-vertex pass reads the vertex list: image, depth, visibility and motion identical.
    const std::vector<std::string> overrides{
        "resolution=192,160", "frames=3",
        "effects=[\"occlusion-culling\", \"lod\", \"simulation\", \"motion-vectors\"]"};
    RenderOptions off;
    off.alias_transients = false;
    off.shaded_format = shader::SHADED_FLOAT;  // the layout below is the 12-byte entries'
    RenderOptions on = off;
    on.alias_transients = true;
    FrameRun a(scene_path("small.json"), overrides, off, "volume-raymarch");
    FrameRun b(scene_path("small.json"), overrides, on, "volume-raymarch");
    for (int f = 1; f < 3; ++f) {
        a.renderer->run_frame(float(f));
        b.renderer->run_frame(float(f));
    }
    EXPECT_EQ(a.get<float>("out_color"), b.get<float>("out_color"));
    EXPECT_EQ(a.get<float>("out_depth"), b.get<float>("out_depth"));
    // The method writes the listed vertices only (the others hold whatever the memory held):
    // compared on the vertex list of the unaliased run, where it can be read back.
    const auto models = a.renderer->models();
    ASSERT_EQ(models.size(), 1u);
    const uint32_t stride = a.renderer->setup().visibility_stride;
    const auto listed = a.get<uint32_t>("vertex_list");
    const uint32_t count = a.get<glm::uvec4>("vertex_list_args")[0].w;
    ASSERT_GT(count, 100u);
    const auto va = a.get<uint32_t>("light_visibility"), vb = b.get<uint32_t>("light_visibility");
    uint32_t differ = 0;
    for (uint32_t k = 0; k < count; ++k)
        for (uint32_t w = 0; w < stride; ++w) {
            const size_t at = size_t(models[0].vertices.x + listed[models[0].render.x + k]) * stride + w;
            differ += va.at(at) != vb.at(at);
        }
    EXPECT_EQ(differ, 0u) << "of " << count << " listed vertices";
    ASSERT_TRUE(b.renderer->resources().has("motion"));
    EXPECT_EQ(a.get<float>("motion"), b.get<float>("motion"));

    const Resources& ra = a.renderer->resources();
    const Resources& rb = b.renderer->resources();
    EXPECT_EQ(ra.alias_heap_bytes(), 0u);
    EXPECT_TRUE(ra.aliases("cull_list").empty());
    // The lists die at the rasterizer, before shade makes `shaded`: they share its bytes, which
    // after the frame are shaded's (its lifetime is the last).
    ASSERT_FALSE(rb.aliases("shaded").empty());
    EXPECT_TRUE(rb.overwritten_by("shaded").empty());
    EXPECT_FALSE(rb.overwritten_by("cull_list").empty());
    const auto& offs = rb.alias_offsets();
    for (const char* t : {"cull_list", "segment_bucket", "raster_list", "vertex_list", "shaded"})
        EXPECT_TRUE(offs.count(t)) << t;
    VkDeviceSize separate = 0;
    for (auto& [name, offset] : offs) separate += rb.size_of(name);
    EXPECT_LT(rb.alias_heap_bytes(), separate);
    // shaded (12 B per drawn vertex) and the vertex list (4 B) alive together: the heap holds
    // both, and the three 4-byte lists fit in shaded's bytes.
    EXPECT_LE(rb.alias_heap_bytes(), rb.size_of("shaded") + rb.size_of("vertex_list") + 2 * 256);
}
