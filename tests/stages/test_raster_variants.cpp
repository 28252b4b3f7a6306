// Every variant of the raster pass (rule64 / rule32, naive / flattened / request stacks per
// workgroup or per subgroup, with and without the cull pass's sorted list) writes the same
// atlas bits as the shipped pass on the same frame, and the 32-bit rule's GPU atlas matches
// its CPU twin.
#include "raster_compare.h"

#include "pipeline/core/error.h"
#include "pipeline/stages/raster.h"
#include "shared/atlas_math.h"
#include "shared/raster_rule32.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;

namespace {

// Clears the atlas and runs one raster variant over the frame's inputs.
std::vector<uint32_t> raster_with(FrameRun& run, const RasterVariant& v, const char* list) {
    auto& ctx = *run.ctx;
    Resources& res = run.renderer->resources();
    const FrameSetup& setup = run.renderer->setup();
    gpu::Program prog = create_raster_program(ctx, v);
    VkCommandBuffer cmd = gpu::begin_commands(ctx);
    auto& atlas = res.get("atlas");
    VkDeviceSize layers = VkDeviceSize(setup.atlas_pixels) * 4 * shader::ATLAS_LAYERS;
    vkCmdFillBuffer(cmd, atlas.buffer, 0, layers, shader::PAYLOAD_EMPTY);
    vkCmdFillBuffer(cmd, atlas.buffer, layers, VkDeviceSize(setup.atlas_pixels) * 4, 0u);
    gpu::compute_barrier(cmd);
    PassContext pc{ctx, cmd, res, setup};
    record_raster(pc, prog, list ? &res.get(list) : nullptr);
    gpu::end_submit_wait(ctx, cmd);
    gpu::destroy_program(ctx, prog);
    auto out = run.get<uint32_t>("atlas");
    out.resize(size_t(setup.atlas_pixels) * (shader::ATLAS_LAYERS + 1));
    return out;
}

size_t differing(const std::vector<uint32_t>& x, const std::vector<uint32_t>& y) {
    size_t n = 0;
    for (size_t i = 0; i < x.size(); ++i) n += x[i] != y[i];
    return n;
}

size_t filled(const std::vector<uint32_t>& atlas, uint32_t pixels) {
    size_t n = 0;
    for (uint32_t p = 0; p < pixels; ++p) n += atlas[p] != shader::PAYLOAD_EMPTY;
    return n;
}

struct Named {
    const char* name;
    RasterVariant v;
};

// rule x loop for a given list mode.
std::vector<Named> variants(bool from_list, uint32_t morton) {
    std::vector<Named> out;
    for (bool rule32 : {false, true}) {
        out.push_back({rule32 ? "rule32 flattened" : "rule64 flattened", {from_list, morton, false, 0, rule32, 0}});
        out.push_back({rule32 ? "rule32 naive" : "rule64 naive", {from_list, morton, true, 0, rule32, 0}});
        out.push_back({rule32 ? "rule32 workgroup stack" : "rule64 workgroup stack",
                       {from_list, morton, false, 0, rule32, kStackWorkgroup}});
        out.push_back({rule32 ? "rule32 subgroup stack" : "rule64 subgroup stack",
                       {from_list, morton, false, 0, rule32, kStackSubgroup}});
        out.push_back({rule32 ? "rule32 naive, 2-hit pipeline" : "rule64 naive, 2-hit pipeline",
                       {from_list, morton, true, 0, rule32, 0, 2}});
        out.push_back({rule32 ? "rule32 flattened, 2-hit pipeline" : "rule64 flattened, 2-hit pipeline",
                       {from_list, morton, false, 0, rule32, 0, 2}});
        if (rule32) {
            out.push_back({"rule32 flattened, column exit", {from_list, morton, false, 0, true, 0, 1, 1}});
            out.push_back({"rule32 flattened, column exit + lead skip", {from_list, morton, false, 0, true, 0, 1, 2}});
            out.push_back({"rule32 flattened, exact column spans", {from_list, morton, false, 0, true, 0, 1, 3}});
            out.push_back({"rule32 exact column spans + subgroup stack",
                           {from_list, morton, false, 0, true, kStackSubgroup, 1, 3}});
        }
    }
    return out;
}

void expect_all_identical(FrameRun& run, bool from_list, const char* list, size_t min_filled) {
    // The frame's own atlas (the shipped pass) is the reference.
    auto reference = run.get<uint32_t>("atlas");
    reference.resize(size_t(run.renderer->setup().atlas_pixels) * (shader::ATLAS_LAYERS + 1));
    EXPECT_GT(filled(reference, run.renderer->setup().atlas_pixels), min_filled);
    for (uint32_t morton : {0u, kMortonWorkgroup, kMortonSubgroup}) {
        if (morton && !from_list) continue;
        for (const Named& n : variants(from_list, morton)) {
            auto atlas = raster_with(run, n.v, list);
            EXPECT_EQ(differing(atlas, reference), 0u)
                << n.name << (morton == kMortonWorkgroup ? " (Morton)" : morton ? " (subgroup Morton)" : "");
        }
    }
}

}  // namespace

TEST(RasterVariants, AllSegmentsSameAtlasBits) {
    FrameRun run(scene_path("small.json"), {"resolution=192,160"});
    expect_all_identical(run, false, nullptr, 3000);
}

TEST(RasterVariants, SortedListSameAtlasBits) {
    RenderOptions opt;
    opt.alias_transients = false;  // the variants re-read the frame's raster_list
    FrameRun run(scene_path("small.json"), {"resolution=192,160", "effects=[\"occlusion-culling\"]"}, opt);
    expect_all_identical(run, true, "raster_list", 3000);
}

// pipeline.raster_order=cull: the raster draws the cull pass's list, the sort pass and its
// buffers are not made, and the atlas and the frame are those of the sorted list, bit for bit.
TEST(RasterVariants, CullOrderDropsTheSortAndKeepsTheAtlas) {
    std::vector<uint32_t> atlas[2];
    std::vector<float> color[2];
    for (int cull : {0, 1}) {
        RenderOptions opt;
        opt.raster_order = cull ? RasterOrder::Cull : RasterOrder::Bucket;
        FrameRun run(scene_path("small.json"), {"resolution=192,160", "effects=[\"occlusion-culling\"]"}, opt);
        const auto names = run.renderer->graph().pass_names();
        EXPECT_EQ(std::count(names.begin(), names.end(), "sort"), cull ? 0 : 1);
        EXPECT_EQ(std::count(names.begin(), names.end(), "raster"), 1);
        for (const char* b : {"raster_list", "segment_bucket", "sort_hist", "sort_cursor"})
            EXPECT_EQ(run.renderer->resources().has(b), !cull) << b;  // the sort's buffers go with it
        atlas[cull] = run.get<uint32_t>("atlas");
        color[cull] = run.get<float>("out_color");
    }
    EXPECT_GT(filled(atlas[0], uint32_t(atlas[0].size() / (shader::ATLAS_LAYERS + 1))), 3000u);
    EXPECT_EQ(differing(atlas[0], atlas[1]), 0u);
    EXPECT_EQ(color[0], color[1]);
}

TEST(RasterVariants, BadVariantsAreRefusedByName) {
    gpu::Context ctx({"", true});
    RasterVariant stack;
    stack.stack = 3;
    RasterVariant none, three, exit64, morton3, exit_stack;
    morton3.morton = 3;
    exit_stack.rule32 = true;
    exit_stack.column_exit = 2;  // only the exact spans (3) take a stack
    exit_stack.stack = kStackSubgroup;
    none.pipeline = 0;
    three.pipeline = 3;
    exit64.column_exit = 1;  // the 64-bit rule
    for (const auto& [v, what] : {std::pair{stack, "stack must be"}, {none, "pipeline must be 1 or 2"}, {three, "pipeline must be 1 or 2"},
                                  {exit64, "column_exit needs the 32-bit rule"}, {morton3, "morton must be"},
                                  {exit_stack, "only the exact column spans (3) take a stack"}}) {
        try {
            create_raster_program(ctx, v);
            ADD_FAILURE() << "accepted: " << what;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
    }
}

TEST(RasterVariants, DownscaledAtlasSameAtlasBits) {
    RenderOptions opt;
    opt.atlas_tiles = 12;
    FrameRun run(scene_path("small.json"), {"resolution=256,256"}, opt);
    ASSERT_GE(run.get<shader::ModelAtlasGpu>("model_atlas")[0].atlas.y, 1u) << "expected a downscale shift";
    expect_all_identical(run, false, nullptr, 500);
}

// Segments drawn with shifted edge functions (s > 0: longer than about 1,700 px).
// (Every segment of the frame, whether or not its box reaches the model's rectangle: the
// case's long segments mostly leave the screen.)
size_t shifted_segments(const std::vector<shader::ModelGpu>& models, const std::vector<shader::ModelAtlasGpu>& placement,
                        const std::vector<shader::ClipVertex>& clip, const std::vector<uint32_t>& flags) {
    size_t n = 0;
    for (size_t slot = 0; slot < models.size(); ++slot) {
        const auto& m = models[slot];
        const uint32_t shift = placement[slot].atlas.y;
        for (uint32_t v = m.vertices.x; v < m.vertices.x + m.vertices.y; ++v) {
            uint32_t stride = std::max(m.draw.x, 1u), f0 = flags[v];
            uint32_t span = shader::segment_span(stride, f0, (stride > 1 && (f0 & shader::VERTEX_HAS_NEXT)) ? flags[v + 1] : 0u);
            if (span == 0) continue;
            const glm::ivec4 c0 = shader::clip_data(clip[v]), c1 = shader::clip_data(clip[v + span]);
            int r = shader::segment_half_width(c0.w, c1.w, shift);
            glm::ivec2 a(c0.x >> shift, c0.y >> shift), b(c1.x >> shift, c1.y >> shift);
            n += shader::rule32_setup(a, b, 0, 0, r).shift > 0;
        }
    }
    return n;
}

TEST(RasterVariants, Rule32MatchesItsCpuTwin) {
    // Close and far cameras, and a 0.05 degree field of view on the hair's silhouette, whose
    // segments are thousands of pixels long (the shifted edge functions run on the GPU).
    const std::vector<std::vector<std::string>> views{{"camera.position=[0.0,1.45,1.0]"},
                                                      {"camera.position=[0.0,1.55,0.25]"},
                                                      {"camera.position=[0.0,1.5,12.0]"},
                                                      {"camera.fov_y_deg=0.05", "camera.target=[0.05,1.58,0.0]"}};
    for (const auto& view : views) {
        std::vector<std::string> sets{"resolution=160,128"};
        sets.insert(sets.end(), view.begin(), view.end());
        FrameRun run(scene_path("small.json"), sets);
        auto gpu_atlas = raster_with(run, {false, false, false, 0, true, 0}, nullptr);
        const CpuRasterFrame in = test::read_raster_inputs(run);
        CpuAtlas cpu = cpu_raster(in.input(true));
        test::AtlasComparison c = test::compare_atlas(gpu_atlas, cpu);
        size_t shifted = shifted_segments(in.models, in.placement, in.clip, in.flags);
        std::printf("%s: %zu layer entries, %zu segments with s > 0\n", view.back().c_str(), c.layer_entries, shifted);
        EXPECT_GT(c.layer_entries, 20u) << view.back();
        EXPECT_EQ(c.layer_mismatches, 0u) << view.back();
        EXPECT_LE(c.max_coverage_diff, test::kCoverageTolerance) << view.back();
        if (view.size() > 1) EXPECT_GT(shifted, 500u) << "the long-segment case lost its long segments";
    }
}
