// Sorting of the visible segments: the counting sort leaves bucket ids non-decreasing (and
// keeps every segment once); the rasterizer's workgroups see their segments in Morton order.
#include <algorithm>

#include "pipeline/stages/cull.h"
#include "pipeline/stages/raster.h"
#include "raster_compare.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;

namespace {

// The segment lists are read back after the frame: not aliased with the later passes' buffers.
RenderOptions lists_kept() {
    RenderOptions opt;
    opt.alias_transients = false;
    return opt;
}

uint32_t visible_count(FrameRun& run, uint32_t model) {
    auto state = run.get<uint32_t>("cull_state");
    return state[cull_visible_index(model)];
}

uint32_t bucket_of(const std::vector<shader::ClipVertex>& clip, uint32_t v, glm::uvec2 res) {
    glm::ivec2 a = glm::ivec2(shader::clip_data(clip[v])) >> 4, b = glm::ivec2(shader::clip_data(clip[v + 1])) >> 4;
    glm::ivec2 mid = glm::clamp((a + b) >> 1, glm::ivec2(0), glm::ivec2(res) - 1);
    return uint32_t(mid.y) / shader::SORT_BUCKET * sort_buckets(res).x + uint32_t(mid.x) / shader::SORT_BUCKET;
}

uint32_t morton(glm::ivec2 p) {
    uint32_t k = 0;
    for (int i = 0; i < 16; ++i) k |= ((uint32_t(p.x) >> i & 1u) << (2 * i)) | ((uint32_t(p.y) >> i & 1u) << (2 * i + 1));
    return k;
}

}  // namespace

TEST(Sort, CountingSortOrdersBucketsAndKeepsEverySegment) {
    FrameRun run(scene_path("small.json"), {"resolution=200,160", "effects=[\"occlusion-culling\"]"}, lists_kept());
    auto clip = run.get<shader::ClipVertex>("clip_vertices");
    auto sorted = run.get<uint32_t>("raster_list");
    auto unsorted = run.get<uint32_t>("cull_list");
    const auto& m = run.renderer->setup().models[0];
    uint32_t n = visible_count(run, 0);
    ASSERT_GT(n, 5000u);
    std::vector<uint32_t> a(sorted.begin() + m.first_vertex, sorted.begin() + m.first_vertex + n);
    std::vector<uint32_t> b(unsorted.begin() + m.first_vertex, unsorted.begin() + m.first_vertex + n);
    uint32_t prev = 0, changes = 0, unsorted_descents = 0;
    for (uint32_t i = 0; i < n; ++i) {
        uint32_t bk = bucket_of(clip, m.first_vertex + a[i], run.renderer->setup().resolution);
        ASSERT_GE(bk, prev) << "at " << i;
        changes += bk != prev;
        prev = bk;
        if (i > 0)
            unsorted_descents += bucket_of(clip, m.first_vertex + b[i], run.renderer->setup().resolution) <
                                 bucket_of(clip, m.first_vertex + b[i - 1], run.renderer->setup().resolution);
    }
    EXPECT_GT(changes, 5u);
    EXPECT_GT(unsorted_descents, n / 20) << "the cull order was already bucket-sorted: the test proves nothing";
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b);
    EXPECT_TRUE(std::adjacent_find(a.begin(), a.end()) == a.end());
}

namespace {
// `morton_mode`: kMortonWorkgroup sorts each workgroup of 64 lanes, kMortonSubgroup each subgroup.
void expect_morton_order(uint32_t morton_mode) {
    FrameRun run(scene_path("small.json"), {"resolution=200,160", "effects=[\"occlusion-culling\"]"}, lists_kept());
    auto& res = run.renderer->resources();
    uint32_t n = visible_count(run, 0);
    const uint32_t run_lanes = morton_mode == kMortonWorkgroup ? 64 : run.ctx->subgroup_size;
    ASSERT_GT(run_lanes, 1u);
    gpu::Buffer& cap = res.create("test_order", 16 + size_t(n + 64) * 8);
    std::vector<uint32_t> header{0, n + 64, 0, 0};
    gpu::upload(*run.ctx, cap, header.data(), 16);
    gpu::Program prog = create_raster_program(*run.ctx, {true, morton_mode, false, 2});
    VkCommandBuffer cmd = gpu::begin_commands(*run.ctx);
    PassContext pc{*run.ctx, cmd, res, run.renderer->setup()};
    record_raster(pc, prog, &res.get("raster_list"), &cap);
    gpu::end_submit_wait(*run.ctx, cmd);
    gpu::destroy_program(*run.ctx, prog);
    auto words = run.get<uint32_t>("test_order");
    auto sorted = run.get<uint32_t>("raster_list");
    auto clip = run.get<shader::ClipVertex>("clip_vertices");
    const auto& m = run.renderer->setup().models[0];
    uint32_t groups = (n + run_lanes - 1) / run_lanes, reordered = 0;
    for (uint32_t g = 0; g < groups; ++g) {
        std::vector<uint32_t> in, out;
        for (uint32_t l = 0; l < run_lanes && g * run_lanes + l < n; ++l) {
            uint32_t i = g * run_lanes + l;
            uint32_t key = words[4 + 2 * i], seg = words[4 + 2 * i + 1];
            uint32_t v = m.first_vertex + seg;
            glm::ivec2 mid = glm::clamp((glm::ivec2(shader::clip_data(clip[v])) + glm::ivec2(shader::clip_data(clip[v + 1]))) >> 5, glm::ivec2(0),
                                        glm::ivec2(0xFFFF));
            ASSERT_EQ(key, morton(mid)) << "lane " << i;
            if (l > 0) ASSERT_GE(key, words[4 + 2 * (i - 1)]) << "lane " << i;
            out.push_back(seg);
            in.push_back(sorted[m.first_vertex + i]);
            reordered += seg != sorted[m.first_vertex + i];
        }
        std::sort(in.begin(), in.end());
        std::sort(out.begin(), out.end());
        ASSERT_EQ(in, out) << "group " << g << " must hold the same segments";
    }
    EXPECT_GT(reordered, n / 4);
}
}  // namespace

TEST(Sort, WorkgroupsRasterizeInMortonOrder) { expect_morton_order(kMortonWorkgroup); }
TEST(Sort, SubgroupsRasterizeInMortonOrder) { expect_morton_order(kMortonSubgroup); }
