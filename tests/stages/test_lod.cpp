// LOD budget arithmetic (the talk's three phases) and the effect on the GPU: a prefix of
// strands, thicker, every other vertex when far; the rasterizer still matches its CPU twin.
#include <cmath>
#include <cstring>
#include <numeric>

#include "pipeline/effects/lod.h"
#include "pipeline/core/error.h"
#include "raster_compare.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;

namespace {

// Strand offsets of n strands of `verts` vertices each.
std::vector<uint32_t> uniform_offsets(uint32_t n, uint32_t verts) {
    std::vector<uint32_t> o(n + 1);
    for (uint32_t i = 0; i <= n; ++i) o[i] = i * verts;
    return o;
}

constexpr double kTile = 64.0 * 64.0;

}  // namespace

TEST(LodBudget, TileBudgetSetsTheStrandCount) {
    auto off = uniform_offsets(20000, 17);  // 16 segments per strand
    LodSettings s;                          // 2000 segments per 64x64 tile
    auto r = compute_lod(s, {{&off, 3 * kTile, 1.f}});
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].strands, 6000u / 16u);  // 3 tiles -> 6000 segments -> 375 strands
    EXPECT_EQ(r[0].segments, 6000u);
    EXPECT_EQ(r[0].vertices, off[375]);
    EXPECT_FLOAT_EQ(r[0].radius_scale, std::sqrt(20000.f / 375.f));
    EXPECT_EQ(r[0].stride, 1u);
    // Doubling the area doubles the strands (until the cap).
    auto r2 = compute_lod(s, {{&off, 6 * kTile, 1.f}});
    EXPECT_EQ(r2[0].strands, 750u);
}

TEST(LodBudget, QualityCapLimitsLargeScreenArea) {
    auto off = uniform_offsets(100000, 9);
    LodSettings s;
    s.max_strands = 65536;
    auto r = compute_lod(s, {{&off, 1e9, 1.f}});
    EXPECT_EQ(r[0].strands, 65536u);
    EXPECT_FLOAT_EQ(r[0].radius_scale, std::sqrt(100000.f / 65536.f));
}

TEST(LodBudget, SmallModelsAreNeverReduced) {
    auto off = uniform_offsets(800, 33);
    LodSettings s;  // min_strands 1000
    s.max_strands = 100;
    s.global_cap = 10;
    auto r = compute_lod(s, {{&off, 0.0, 100.f}});
    EXPECT_EQ(r[0].strands, 800u);
    EXPECT_EQ(r[0].segments, 800u * 32u);
    EXPECT_FLOAT_EQ(r[0].radius_scale, 1.f);
}

TEST(LodBudget, GlobalCapReducesProportionally) {
    auto a = uniform_offsets(50000, 33), b = uniform_offsets(50000, 17), small = uniform_offsets(500, 33);
    LodSettings s;
    s.global_cap = 200000;
    // Areas giving 300000 and 100000 segments, plus 16000 fixed: 416000 > cap.
    auto r = compute_lod(s, {{&a, 150 * kTile, 1.f}, {&b, 50 * kTile, 1.f}, {&small, 1e6, 1.f}});
    EXPECT_EQ(r[2].strands, 500u);
    uint64_t total = r[0].segments + r[1].segments + r[2].segments;
    EXPECT_LE(total, s.global_cap);
    EXPECT_GT(total, s.global_cap - 32 - 16);  // tight up to one strand per model
    // Same factor for both: (200000 - 16000) / 400000 = 0.46.
    EXPECT_NEAR(double(r[0].segments) / 300000.0, 0.46, 1e-3);
    EXPECT_NEAR(double(r[1].segments) / 100000.0, 0.46, 1e-3);
    EXPECT_TRUE(r[0].reduced_by_cap);
    EXPECT_FLOAT_EQ(r[0].radius_scale, std::sqrt(50000.f / float(r[0].strands)));
    // Under the cap nothing changes.
    s.global_cap = 1000000;
    auto u = compute_lod(s, {{&a, 150 * kTile, 1.f}});
    EXPECT_EQ(u[0].segments, 300000u);
    EXPECT_FALSE(u[0].reduced_by_cap);
}

TEST(LodBudget, FarModelsSkipEveryOtherVertex) {
    std::vector<uint32_t> off{0, 5, 9, 17};  // strands of 4, 3 and 7 segments
    LodSettings s;
    s.min_strands = 0;
    s.skip_distance = 10.f;
    auto near_r = compute_lod(s, {{&off, 1e9, 5.f}});
    auto far_r = compute_lod(s, {{&off, 1e9, 20.f}});
    EXPECT_EQ(near_r[0].stride, 1u);
    EXPECT_EQ(far_r[0].stride, 2u);
    EXPECT_EQ(far_r[0].segments, 14u);
    EXPECT_EQ(far_r[0].drawn_segments, 2u + 2u + 4u);  // ceil(4/2), ceil(3/2), ceil(7/2)
}

TEST(LodBudget, VertexBoundHoldsEveryFrameTheCapAllows) {
    // Strands of mixed lengths (3 to 40 segments) so the bound's 1 / min_segments matters.
    std::vector<uint32_t> mixed{0};
    for (uint32_t k = 0; k < 20000; ++k) mixed.push_back(mixed.back() + 4 + (k * 7919u) % 38);
    auto uniform = uniform_offsets(30000, 33), small = uniform_offsets(500, 9);
    LodSettings s;
    s.global_cap = 250000;
    const uint64_t all = uint64_t(mixed.back()) + uniform.back() + small.back();
    const uint64_t bound = lod_vertex_bound(s, {&mixed, &uniform, &small});
    // Reducible models hold at most (cap - the small model's segments) * (1 + 1/3) vertices.
    const uint64_t fixed_segments = 500 * 8, flexible = s.global_cap - fixed_segments;
    EXPECT_EQ(bound, small.back() + flexible + flexible / 3);
    EXPECT_LT(bound, all);
    // No frame draws more: any screen areas, near or far (the stride does not change the
    // prefix held), up to the quality cap.
    for (double area : {1e3, 1e5, 1e6, 1e8})
        for (uint32_t max_strands : {100u, 5000u, 65536u}) {
            s.max_strands = max_strands;
            auto r = compute_lod(s, {{&mixed, area, 1.f}, {&uniform, area * 3, 9.f}, {&small, area, 1.f}});
            uint64_t drawn = r[0].vertices + r[1].vertices + r[2].vertices;
            EXPECT_LE(drawn, bound) << area << " " << max_strands;
        }
    // Strands of 32 segments each at the cap hold exactly cap * 33 / 32.
    s.global_cap = 32 * 1000;
    EXPECT_EQ(lod_vertex_bound(s, {&uniform}), 33u * 1000);
    // Under the cap the bound is every vertex; a model too small to reduce is always whole.
    s.global_cap = 10000000;
    EXPECT_EQ(lod_vertex_bound(s, {&mixed, &uniform}), uint64_t(mixed.back()) + uniform.back());
    s.global_cap = 10;
    EXPECT_EQ(lod_vertex_bound(s, {&small}), small.back());
}

TEST(LodBudget, ProjectedAreaOfABox) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=200,100"});
    CameraMatrices cam = camera_matrices(scene, 0);
    Bounds near_box{glm::vec3(-0.1f, 1.35f, -0.1f), glm::vec3(0.1f, 1.55f, 0.1f)};
    Bounds far_box{glm::vec3(-0.1f, 1.35f, -5.1f), glm::vec3(0.1f, 1.55f, -4.9f)};
    double a = projected_area(near_box, cam.view_proj, {200, 100});
    double b = projected_area(far_box, cam.view_proj, {200, 100});
    EXPECT_GT(a, 1000.0);
    EXPECT_LE(a, 200.0 * 100.0);
    EXPECT_LT(b, a / 10.0);
    Bounds behind{glm::vec3(-0.1f, 1.35f, 0.9f), glm::vec3(0.1f, 1.55f, 1.2f)};  // straddles the camera
    EXPECT_EQ(projected_area(behind, cam.view_proj, {200, 100}), 200.0 * 100.0);
}

TEST(LodScene, BadLodSettingsAreRefused) {
    for (const char* bad : {"lod={\"max_strands\":0}", "lod={\"tile_budget\":-1}", "lod={\"strands\":5}",
                            "lod={\"skip_distance\":\"far\"}"}) {
        try {
            load_scene(scene_path("small.json"), {bad});
            FAIL() << bad;
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()).rfind(scene_path("small.json"), 0), 0u) << e.what();
            EXPECT_NE(std::string(e.what()).find("lod"), std::string::npos) << e.what();
        }
    }
}

TEST(LodFrame, DrawsAPrefixThickerAndMatchesTheCpuRasterizer) {
    FrameRun run(scene_path("small.json"),
                 {"resolution=128,128", "effects=[\"lod\"]", "lod={\"max_strands\":1200,\"min_strands\":100,\"tile_budget\":1e6}"});
    auto models = run.get<shader::ModelGpu>("models");
    const Groom& g = run.assets.grooms[0];
    EXPECT_EQ(models[0].vertices.y, g.strand_offsets[1200]);
    EXPECT_FLOAT_EQ(models[0].lod.x, std::sqrt(float(g.strand_count()) / 1200.f));
    // The projected radius of a kept vertex grew by the scale.
    auto clip = run.get<shader::ClipVertex>("clip_vertices");
    auto pos = run.get<glm::vec4>("positions");
    uint32_t v = 3;
    float z = -(camera_matrices(run.scene, 0).view * glm::vec4(glm::vec3(pos[v]), 1.f)).z;
    float focal = 128.f / (2.f * std::tan(glm::radians(run.scene.camera.fov_y_deg) * 0.5f));
    float expected = pos[v].w * models[0].lod.x * focal / z;
    float got;
    std::memcpy(&got, &clip[v].radius, 4);
    EXPECT_NEAR(got, expected, 1e-4f * expected);
    const auto& rep = run.renderer->effect_report().at("lod");
    EXPECT_EQ(rep.at("models")[0].at("strands").get<uint32_t>(), 1200u);
    EXPECT_EQ(run.renderer->setup().models[0].segment_count, rep.at("drawn_segments").get<uint64_t>());
    auto c = strandlab::test::compare(run, 2);
    EXPECT_GT(c.layer_entries, 1000u);
    EXPECT_EQ(c.layer_mismatches, 0u);
    EXPECT_LE(c.max_coverage_diff, strandlab::test::kCoverageTolerance);
    EXPECT_LT(c.max_image_diff, 1e-3);
    // No payload names a segment beyond the prefix.
    auto atlas = run.get<uint32_t>("atlas");
    uint32_t ap = run.renderer->setup().atlas_pixels;
    for (size_t i = 0; i < size_t(shader::ATLAS_LAYERS) * ap; ++i)
        if (atlas[i] != shader::PAYLOAD_EMPTY) ASSERT_LT(atlas[i] & shader::SEGMENT_MASK, models[0].vertices.y);
}

TEST(LodFrame, EveryOtherVertexMatchesTheCpuRasterizer) {
    FrameRun run(scene_path("small.json"), {"resolution=128,128", "effects=[\"lod\"]", "lod={\"skip_distance\":0.5,\"tile_budget\":1e6}"});
    auto models = run.get<shader::ModelGpu>("models");
    ASSERT_EQ(models[0].draw.x, 2u);
    auto c = strandlab::test::compare(run, 2);
    EXPECT_GT(c.layer_entries, 1000u);
    EXPECT_EQ(c.layer_mismatches, 0u);
    EXPECT_LT(c.max_image_diff, 1e-3);
    // Only even (or tip) vertices start a drawn segment.
    auto atlas = run.get<uint32_t>("atlas");
    auto flags = run.get<uint32_t>("vertex_flags");
    uint32_t ap = run.renderer->setup().atlas_pixels;
    for (size_t i = 0; i < size_t(shader::ATLAS_LAYERS) * ap; ++i)
        if (atlas[i] != shader::PAYLOAD_EMPTY)
            ASSERT_EQ(flags[models[0].vertices.x + (atlas[i] & shader::SEGMENT_MASK)] & shader::VERTEX_ODD, 0u);
    Image img = run.renderer->read_image();
    for (float x : img.data) ASSERT_TRUE(std::isfinite(x));
}

TEST(LodFrame, DrawnVertexBuffersHoldTheCapNotTheGrooms) {
    // Two grooms of 1024 strands x 16 segments (32,768 segments) under a cap of 12,000: the
    // drawn-vertex buffers hold 12,000 + 12,000 / 16 vertices, the second groom's prefix
    // right after the first's. Culling and the sort run too (their lists are drawn-vertex
    // buffers); every vertex of the prefixes is shaded (pipeline.every_vertex).
    const std::vector<std::string> lod{"effects=[\"lod\",\"occlusion-culling\"]",
                                       "lod={\"min_strands\":100,\"tile_budget\":1e6,\"global_cap\":12000}"};
    RenderOptions every;
    every.every_vertex = true;
    FrameRun run(scene_path("small-overflow.json"), lod, every);
    const auto& setup = run.renderer->setup();
    ASSERT_EQ(setup.drawn_vertex_capacity, 12000u + 12000u / 16);
    EXPECT_EQ(run.renderer->resources().get("clip_vertices").size, setup.drawn_vertex_capacity * sizeof(shader::ClipVertex));
    EXPECT_EQ(run.renderer->resources().get("raster_list").size, setup.drawn_vertex_capacity * 4);
    auto models = run.get<shader::ModelGpu>("models");
    models.resize(2);
    const shader::ModelGpu& g0 = models[0].vertices.w == 0 ? models[0] : models[1];
    const shader::ModelGpu& g1 = models[0].vertices.w == 1 ? models[0] : models[1];
    ASSERT_LT(g0.vertices.y, run.assets.grooms[0].vertex_count());  // the cap cut both
    EXPECT_EQ(g0.render.x, 0u);
    EXPECT_EQ(g1.render.x, g0.vertices.y);
    EXPECT_LT(g1.render.x, g1.vertices.x);
    EXPECT_LE(uint64_t(g1.render.x) + g1.vertices.y, setup.drawn_vertex_capacity);

    // The second groom's slots hold its vertices' projections (transform.comp.glsl's rule).
    auto clip = run.get<shader::ClipVertex>("clip_vertices");
    auto pos = run.get<glm::vec4>("positions");
    const glm::mat4 vp = camera_matrices(run.scene, 0).view_proj;
    for (uint32_t i = 0; i < g1.vertices.y; i += 97) {
        glm::vec4 c = vp * glm::vec4(glm::vec3(pos[g1.vertices.x + i]), 1.f);
        glm::vec2 fx = (glm::vec2(c) / c.w * 0.5f + 0.5f) * glm::vec2(setup.resolution) * float(1 << shader::SUBPIXEL_BITS);
        EXPECT_NEAR(shader::clip_data(clip[g1.render.x + i]).x, std::floor(fx.x), 1.0) << i;
        EXPECT_NEAR(shader::clip_data(clip[g1.render.x + i]).y, std::floor(fx.y), 1.0) << i;
    }
    // The atlas and the image match the CPU twins, which read the same slots.
    auto c = strandlab::test::compare(run, 2);
    EXPECT_GT(c.layer_entries, 1000u);
    EXPECT_EQ(c.layer_mismatches, 0u);
    EXPECT_LT(c.max_image_diff, 1e-3);

    // Shading does not depend on the strand count: each prefix vertex's colour is the one the
    // full render gives the same vertex at its global index.
    FrameRun full(scene_path("small-overflow.json"), {}, every);
    auto shaded = run.renderer->read_shaded(), reference = full.renderer->read_shaded();
    size_t lit = 0;
    for (const shader::ModelGpu* m : {&g0, &g1})
        for (uint32_t i = 0; i < m->vertices.y; ++i) {
            ASSERT_EQ(glm::vec3(shaded[m->render.x + i]), glm::vec3(reference[m->vertices.x + i])) << i;
            lit += shaded[m->render.x + i].x > 0.f;
        }
    EXPECT_GT(lit, size_t(g1.vertices.y) / 4);
}

TEST(DrawnVertexFrame, Rgb9e5ShadedTakesFourBytesAndKeepsTheRadianceWithinItsPrecision) {
    RenderOptions exact, packed;
    exact.every_vertex = packed.every_vertex = true;
    exact.shaded_format = shader::SHADED_FLOAT;
    packed.shaded_format = shader::SHADED_RGB9E5;
    FrameRun a(scene_path("small.json"), {"resolution=128,128"}, exact), b(scene_path("small.json"), {"resolution=128,128"}, packed);
    const uint64_t slots = b.renderer->setup().drawn_vertex_capacity;
    EXPECT_EQ(b.renderer->resources().get("shaded").size, slots * 4);
    EXPECT_EQ(a.renderer->resources().get("shaded").size, slots * 12);
    auto f = a.get<glm::vec3>("shaded");
    auto w = b.get<uint32_t>("shaded");
    size_t lit = 0;
    for (size_t v = 0; v < slots; ++v) {
        const glm::vec3 d = shader::unpack_rgb9e5(w[v]);
        const float top = std::max({f[v].x, f[v].y, f[v].z});
        for (int k = 0; k < 3; ++k) ASSERT_LE(std::abs(d[k] - f[v][k]), std::max(top / 512.f, std::ldexp(1.f, -25))) << v << " " << k;
        lit += top > 0.f;
    }
    EXPECT_GT(lit, slots / 2);
    // Composed from the packed radiance: the image moves by a fraction of a percent at most.
    Image ia = a.renderer->read_image(), ib = b.renderer->read_image();
    double worst = 0, peak = 0;
    for (size_t i = 0; i < ia.data.size(); ++i) {
        worst = std::max(worst, double(std::abs(ia.data[i] - ib.data[i])));
        peak = std::max(peak, double(ia.data[i]));
    }
    EXPECT_GT(peak, 0.0);
    EXPECT_LE(worst, peak / 256.0);
}
