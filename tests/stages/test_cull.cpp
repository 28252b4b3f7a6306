// Culling (frustum, occlusion, hat) and its visible list: conservative against the
// rasterizer (the atlas stays exact against the CPU rasterizer of every segment), the
// shapes cull what they should, and one visibility-bit atomic per subgroup.
#include "pipeline/effects/culling.h"
#include "pipeline/stages/cull.h"
#include "pipeline/core/error.h"
#include "raster_compare.h"
#include "graph_order.h"

#include <algorithm>

using namespace strandlab;
using strandlab::test::compare;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;

namespace {

struct Visible {
    std::vector<uint32_t> bits;
    std::vector<shader::CullModelGpu> models;
    bool at(uint32_t model_first, uint32_t groom, uint32_t seg) const {
        uint32_t w = model_first / 32 + groom + seg / 32;
        return (bits[w] >> (seg % 32)) & 1u;
    }
};

Visible read_visible(FrameRun& run) {
    Visible v;
    v.bits = run.get<uint32_t>("segment_visible");
    auto state = run.get<uint32_t>("cull_state");
    size_t n = run.renderer->setup().models.size();
    v.models.resize(n);
    std::memcpy(v.models.data(), state.data() + shader::CULL_HEADER_UINTS, n * sizeof(shader::CullModelGpu));
    return v;
}

uint64_t all_segments(FrameRun& run) {
    uint64_t s = 0;
    for (auto& m : run.renderer->setup().models) s += m.segment_count;
    return s;
}

}  // namespace

TEST(Cull, OcclusionIsExactAgainstTheCpuRasterizer) {
    // The back of the groom hides behind the head: culled, and the atlas is unchanged.
    FrameRun run(scene_path("small.json"), {"resolution=320,320", "effects=[\"occlusion-culling\"]"});
    auto names = run.renderer->graph().pass_names();
    std::vector<std::string> expected{"atlas_alloc", "clear",      "compose", "cull",  "depth_downsample", "mesh_raster",
                                      "mesh_shade",  "raster",     "shade",   "sort",  "transform",        "vertex_list"};
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, expected);
    EXPECT_EQ(test::data_order_violation(run.renderer->graph()), "");
    Visible v = read_visible(run);
    uint64_t visible = v.models[0].args.w, total = all_segments(run);
    std::printf("visible %llu of %llu segments\n", (unsigned long long)visible, (unsigned long long)total);
    EXPECT_LT(visible, total * 9 / 10) << "expected the head to occlude part of the groom";
    EXPECT_GT(visible, total / 10);
    auto c = compare(run, 2);
    EXPECT_GT(c.layer_entries, 2000u);
    EXPECT_EQ(c.layer_mismatches, 0u);
    EXPECT_LE(c.max_coverage_diff, strandlab::test::kCoverageTolerance);
    EXPECT_LT(c.max_image_diff, 1e-3);
}

TEST(Cull, OffScreenSegmentsAreCulledExactly) {
    // The camera looks past the head: most of it is off screen.
    FrameRun run(scene_path("small.json"),
                 {"resolution=128,128", "effects=[\"occlusion-culling\"]", "camera.target=[0.6,1.45,0.0]"});
    Visible v = read_visible(run);
    auto clip = run.get<shader::ClipVertex>("clip_vertices");
    auto flags = run.get<uint32_t>("vertex_flags");
    const auto& m = run.renderer->setup().models[0];
    uint32_t far_off = 0;
    for (uint32_t s = 0; s < m.vertex_count; ++s) {
        uint32_t g = m.first_vertex + s;
        if (!(flags[g] & shader::VERTEX_HAS_NEXT)) continue;
        glm::ivec2 a = glm::ivec2(shader::clip_data(clip[g])) >> 4, b = glm::ivec2(shader::clip_data(clip[g + 1])) >> 4;
        // Far (> 60 px) beyond the left edge: must be culled.
        if (std::max(a.x, b.x) < -60) {
            ++far_off;
            ASSERT_FALSE(v.at(m.first_vertex, 0, s)) << "segment " << s;
        }
    }
    EXPECT_GT(far_off, 1000u);
    auto c = compare(run, 2);
    EXPECT_EQ(c.layer_mismatches, 0u);
    EXPECT_LT(c.max_image_diff, 1e-3);
}

TEST(Cull, HatBoxMinusSphere) {
    // A box over the top of the head culls the hair in it, except inside the sphere.
    FrameRun run(scene_path("small.json"),
                 {"resolution=128,128", "effects=[\"hat-culling\"]",
                  "hat={\"center\":[0,1.62,0],\"half_extents\":[0.12,0.06,0.12],\"sphere_offset\":[0,-0.04,0.05],"
                  "\"sphere_radius\":0.06}"});
    Visible v = read_visible(run);
    auto pos = run.get<glm::vec4>("positions");
    auto flags = run.get<uint32_t>("vertex_flags");
    const Hat& hat = *run.scene.hat;
    glm::mat4 box = hat_box_matrix(hat, 0);
    glm::vec3 sc = hat.center.at(0) + hat.sphere_offset;
    auto in_box = [&](glm::vec3 p) { return glm::all(glm::lessThanEqual(glm::abs(glm::vec3(box * glm::vec4(p, 1))), glm::vec3(0.999f))); };
    auto out_box = [&](glm::vec3 p) { return glm::any(glm::greaterThan(glm::abs(glm::vec3(box * glm::vec4(p, 1))), glm::vec3(1.001f))); };
    auto in_sphere = [&](glm::vec3 p) { return glm::distance(p, sc) < hat.sphere_radius * 0.999f; };
    const auto& m = run.renderer->setup().models[0];
    uint32_t culled = 0, kept_in_sphere = 0, kept_outside = 0;
    for (uint32_t s = 0; s < m.vertex_count; ++s) {
        uint32_t g = m.first_vertex + s;
        if (!(flags[g] & shader::VERTEX_HAS_NEXT)) continue;
        glm::vec3 a(pos[g]), b(pos[g + 1]);
        if (in_box(a) && in_box(b) && glm::distance(a, sc) > hat.sphere_radius * 1.001f &&
            glm::distance(b, sc) > hat.sphere_radius * 1.001f) {
            ++culled;
            ASSERT_FALSE(v.at(m.first_vertex, 0, s)) << "segment " << s << " is in the box, outside the sphere";
        } else if (in_box(a) && in_sphere(a) && in_sphere(b)) {
            ++kept_in_sphere;
            ASSERT_TRUE(v.at(m.first_vertex, 0, s)) << "segment " << s << " is in the preserving sphere";
        } else if (out_box(a) && out_box(b)) {
            ++kept_outside;
        }
    }
    EXPECT_GT(culled, 500u);
    EXPECT_GT(kept_in_sphere, 20u);
    EXPECT_GT(kept_outside, 1000u);
    // Hat off: nothing culled by it.
    run.renderer->run_frame(0);
    FrameRun off(scene_path("small.json"),
                 {"resolution=128,128", "effects=[\"hat-culling\"]",
                  "hat={\"center\":[0,1.62,0],\"half_extents\":[0.12,0.06,0.12],\"worn\":0}"});
    EXPECT_GT(read_visible(off).models[0].args.w, v.models[0].args.w + culled / 2);
}

TEST(Cull, HatAnimatesOnAndOff) {
    FrameRun run(scene_path("hat.json"), {"resolution=96,96"});
    std::vector<uint32_t> visible;
    for (float f : {0.f, float(run.scene.frames - 1)}) {
        run.renderer->run_frame(f);
        visible.push_back(read_visible(run).models[0].args.w);
        EXPECT_EQ(run.renderer->effect_report().at("culling").at("hat").at("worn").get<bool>(), f == 0.f);
    }
    EXPECT_LT(visible[0], visible[1] * 9 / 10) << "the hat culls at frame 0 and not at the last frame";
}

TEST(Cull, OneVisibilityAtomicPerSubgroup) {
    // Frustum only, the whole groom on screen: every subgroup has a visible segment and
    // raises its bits with one atomicOr.
    FrameRun run(scene_path("small.json"),
                 {"resolution=128,128", "effects=[\"hat-culling\"]",
                  "hat={\"center\":[0,0,0],\"half_extents\":[0.01,0.01,0.01],\"worn\":0}"});
    auto pass = make_cull_pass(*run.ctx, {false, false, true});
    VkCommandBuffer cmd = gpu::begin_commands(*run.ctx);
    PassContext pc{*run.ctx, cmd, run.renderer->resources(), run.renderer->setup()};
    pass->record(pc);
    gpu::end_submit_wait(*run.ctx, cmd);
    auto state = run.get<uint32_t>("cull_state");
    uint32_t sg = run.ctx->subgroup_size;
    ASSERT_GT(sg, 0u);
    ASSERT_LE(sg, 32u);
    uint64_t expected = 0, segments = 0;
    for (auto& m : run.renderer->setup().models) {
        expected += (m.vertex_count + sg - 1) / sg;
        segments += m.segment_count;
    }
    Visible v = read_visible(run);
    EXPECT_EQ(v.models[0].args.w, segments) << "all segments visible";
    EXPECT_EQ(state[1], expected) << "subgroup " << sg;
    uint64_t bits = 0;
    for (uint32_t w : v.bits) bits += __builtin_popcount(w);
    EXPECT_EQ(bits, segments);
}

TEST(Cull, HatCullingWithoutAHatIsRefused) {
    try {
        load_scene(scene_path("small.json"), {"effects=[\"hat-culling\"]"});
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("hat"), std::string::npos);
    }
}
