// baked-sh's dynamic re-bake (parameter rebake_budget, methods/baked_sh_rebake.h): the GPU's
// ray set against the offline bake's, the GPU re-bake of a static pose with the budget at
// every vertex against the offline (Embree) bake, the round-robin order, a turned head in the
// strand frame, and the parameter's validation. small.json at 256-512 strands and 64x64 on
// lavapipe (validation on).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <glm/gtc/packing.hpp>

#include "methods/bake/baked_sh_bake.h"
#include "methods/baked_sh.h"
#include "methods/reference/transmittance_error.h"
#include "pipeline/core/animation.h"
#include "pipeline/core/error.h"
#include "pipeline/core/skin_binding.h"
#include "pipeline/renderer.h"
#include "shaders/methods/baked_rebake.h"
#include "visibility_agreement.h"

namespace strandlab {
namespace {

const std::string kSmall = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json";

std::filesystem::path temp_file(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() / "strandlab_test_baked_sh_rebake";
    std::filesystem::create_directories(dir);
    return dir / name;
}

TEST(BakedShRebake, GpuRaySetIsTheOfflineBakes) {
    // The shared header's C++ instantiation (the arithmetic the shader compiles) against the
    // bake's stratified_direction: the same Rng streams, the spiral's fraction in float.
    float worst = 0.f;
    for (uint32_t n : {1u, 2u, 7u, 16u, 32u, 64u})
        for (uint64_t v : {0ull, 1ull, 12345ull, 51199ull, 3000000ull})
            for (uint64_t seed : {1ull, 7ull, (1ull << 40) + 3})
                for (uint32_t i = 0; i < n; ++i) {
                    const glm::vec3 a = shader::rebake_direction(i, n, v, seed), b = stratified_direction(i, n, v, seed);
                    worst = std::max(worst, glm::length(a - b));
                }
    std::printf("[ measured ] GPU ray set vs the bake's: at most %.2e apart\n", worst);
    EXPECT_LT(worst, 2e-5f);
}

struct RebakeRun {
    std::vector<uint32_t> visibility;
    std::vector<uint16_t> coeffs;  // baked_sh after the frames, half floats
    shader::RebakeGridGpu grid{};
};

RebakeRun render(const Scene& scene, const SceneAssets& assets, const std::string& file, const std::string& frame,
           uint32_t budget, const std::vector<float>& times) {
    gpu::Context ctx({"", true});
    BakedShMethod m;
    m.configure({{"file", file}, {"frame", frame}, {"rebake_budget", budget}});
    RenderOptions opt;
    Renderer r(ctx, scene, assets, m, opt);
    for (float t : times) r.run_frame(t);
    RebakeRun out;
    out.visibility = gpu::download<uint32_t>(ctx, r.resources().get("light_visibility"));
    out.coeffs = gpu::download<uint16_t>(ctx, r.resources().get("baked_sh"));
    if (budget > 0) out.grid = read_rebake_grid(ctx, r.resources());
    EXPECT_EQ(ctx.validation_messages, 0);
    return out;
}

using test::Agreement;
using test::compare_visibility;

std::vector<std::string> small_static() { return {"resolution=64,64", "grooms[0].procedural.strands=256"}; }

TEST(BakedShRebake, FullBudgetOnAStaticPoseAgreesWithTheOfflineBake) {
    const Scene scene = load_scene(kSmall, small_static());
    const SceneAssets assets = load_assets(scene);
    BakedShSettings s;
    s.rays = 32;
    const BakedSh bake = bake_baked_sh(scene, assets, s, nullptr, 0, false);
    ASSERT_EQ(bake.frame, 0u);  // static: the strand frame is the world frame
    const auto file = temp_file("static.bsh");
    write_baked_sh(file, bake);
    const uint32_t nv = uint32_t(bake.vertex_count());
    const RebakeRun offline = render(scene, assets, file.string(), "strand", 0, {0.f});
    const RebakeRun gpu = render(scene, assets, file.string(), "strand", nv, {0.f});
    EXPECT_EQ(gpu.grid.refs.z, 0u);  // no frame skipped for overflow
    EXPECT_EQ(gpu.grid.refs.w, 1u);  // one re-bake
    EXPECT_GT(gpu.grid.refs.x, 0u);
    // Coefficients: the L0 term is 4 pi / (rays sqrt(4 pi)) per crossing, so one ray seeing one
    // crossing more or less moves c0 by 0.111 (32 rays).
    const uint32_t K = bake.coefficient_count();
    ASSERT_EQ(gpu.coeffs.size() >= size_t(nv) * K, true);
    double c0_mae = 0, c0_max = 0;
    uint64_t exact = 0;
    for (uint32_t v = 0; v < nv; ++v) {
        const float a = glm::unpackHalf1x16(gpu.coeffs[size_t(v) * K]), b = glm::unpackHalf1x16(bake.coeffs[size_t(v) * K]);
        c0_mae += std::abs(a - b);
        c0_max = std::max<double>(c0_max, std::abs(a - b));
        bool same = true;
        for (uint32_t k = 0; k < K; ++k)
            same &= std::abs(glm::unpackHalf1x16(gpu.coeffs[size_t(v) * K + k]) -
                             glm::unpackHalf1x16(bake.coeffs[size_t(v) * K + k])) <= 2e-3f * (1.f + std::abs(b));
        exact += same;
    }
    c0_mae /= nv;
    const Agreement g = compare_visibility(gpu.visibility, offline.visibility, scene, 0.f);
    std::printf("[ measured ] GPU re-bake vs Embree bake, %u vertices x 32 rays (%u grid references): %.3f%% of the "
                "vertices with every coefficient within half-float rounding, c0 MAE %.5f (max %.3f); "
                "transmittance %.4f%% of %llu pairs within 1/255, max %d/255, MAE %.6f\n",
                nv, gpu.grid.refs.x, 100.0 * double(exact) / nv, c0_mae, c0_max, 100.0 * g.within_one,
                (unsigned long long)g.pairs, g.max_steps, g.mae);
    RecordProperty("within_one", std::to_string(g.within_one));
    RecordProperty("mae", std::to_string(g.mae));
    // Pinned from the measurement above (see results/dynamic-rebake/README.md): the GPU's
    // capsules and triangles, in float, against Embree's curves flip a grazing ray now and then.
    EXPECT_GE(double(exact) / nv, 0.95);
    EXPECT_GE(g.within_one, 0.99);
    EXPECT_LE(g.mae, 1.0 / 255.0);
}

TEST(BakedShRebake, RoundRobinRebakesTheBudgetAndKeepsTheRest) {
    const Scene scene = load_scene(kSmall, small_static());
    const SceneAssets assets = load_assets(scene);
    BakedShSettings s;
    s.rays = 8;
    const BakedSh bake = bake_baked_sh(scene, assets, s, nullptr, 0, false);
    // A bake whose every coefficient is a marker the re-bake cannot produce (half 1000.0):
    // afterwards a vertex is re-baked iff its coefficients changed.
    BakedSh marked = bake;
    const uint16_t marker = glm::packHalf1x16(1000.f);
    std::fill(marked.coeffs.begin(), marked.coeffs.end(), marker);
    const auto file = temp_file("marked.bsh");
    write_baked_sh(file, marked);
    const uint32_t nv = uint32_t(bake.vertex_count()), K = bake.coefficient_count();
    const uint32_t budget = nv / 3 + 7;  // not a divisor: the third frame wraps around
    for (uint32_t frames : {1u, 2u, 3u}) {
        const RebakeRun r = render(scene, assets, file.string(), "strand", budget, std::vector<float>(frames, 0.f));
        EXPECT_EQ(r.grid.refs.w, frames);
        uint64_t rebaked = 0, wrong = 0;
        for (uint32_t v = 0; v < nv; ++v) {
            const bool kept = r.coeffs[size_t(v) * K] == marker;
            // Frame f re-bakes [(f budget) mod nv, +budget): after `frames` frames the first
            // min(frames budget, nv) vertices in round-robin order.
            const bool expect_rebaked = uint64_t(v) < std::min<uint64_t>(uint64_t(frames) * budget, nv);
            rebaked += !kept;
            wrong += kept == expect_rebaked;
        }
        EXPECT_EQ(wrong, 0u) << frames << " frames";
        EXPECT_EQ(rebaked, std::min<uint64_t>(uint64_t(frames) * budget, nv)) << frames << " frames";
    }
}

// small.json with skinning and a head turning rigidly by `deg` about y between frames 0 and 1.
std::vector<std::string> turning_head(float deg) {
    return {"resolution=64,64", "grooms[0].procedural.strands=256", "effects=[\"skinning\"]",
            fmt::format("meshes[0].animation={{\"pivot\":[0,1.5,0],\"blend\":[0,0],"
                        "\"rotate_deg\":{{\"keys\":[[0,[0,0,0]],[1,[0,{},0]]]}}}}",
                        deg)};
}

TEST(BakedShRebake, StrandFrameRebakeOfATurnedHeadAgreesWithABakeInThatPose) {
    // The re-bake in the strand frame traces each vertex's rays turned by its CURRENT frame and
    // stores them in that frame: on a head turned by 60 degrees it must see what a bake in the
    // turned pose sees (bake_baked_sh_posed: the same rays turned with the head).
    const Scene scene = load_scene(kSmall, turning_head(60.f));
    const SceneAssets rest = load_assets(scene);
    SceneAssets posed = rest;
    posed.meshes[0].positions = animate_mesh(scene.meshes[0], rest.meshes[0], 1.f, &posed.meshes[0].normals);
    posed.grooms[0].positions =
        skin_positions(bind_groom(rest.grooms[0], rest.meshes[0]).lods[0], rest.grooms[0], rest.meshes[0],
                       posed.meshes[0].positions);
    BakedShSettings s;
    s.rays = 16;
    const BakedSh rest_bake = bake_baked_sh(scene, rest, s, nullptr, 0, false);
    ASSERT_EQ(rest_bake.frame, shader::FRAME_ROOT_SKIN);
    const BakedSh pose_bake = bake_baked_sh_posed(scene, rest, posed, s);
    const auto rest_file = temp_file("turn-rest.bsh"), pose_file = temp_file("turn-pose.bsh");
    write_baked_sh(rest_file, rest_bake);
    write_baked_sh(pose_file, pose_bake);
    const uint32_t nv = uint32_t(rest_bake.vertex_count());
    const RebakeRun truth = render(scene, rest, pose_file.string(), "world", 0, {1.f});
    // The rest bake (root frame) with every vertex re-baked in the turned pose.
    const RebakeRun rebaked = render(scene, rest, rest_file.string(), "strand", nv, {1.f});
    const Agreement g = compare_visibility(rebaked.visibility, truth.visibility, scene, 1.f);
    std::printf("[ measured ] 60 deg turn, strand-frame re-bake vs a bake in the pose: %.4f%% of %llu pairs within "
                "1/255, max %d/255, MAE %.6f\n",
                100.0 * g.within_one, (unsigned long long)g.pairs, g.max_steps, g.mae);
    EXPECT_GE(g.within_one, 0.99);
    EXPECT_LE(g.mae, 1.0 / 255.0);
}

TEST(BakedShRebake, BudgetIsValidated) {
    auto settings = [](const nlohmann::json& overrides) {
        BakedShMethod m;
        m.configure(overrides);
        return baked_sh_settings(m.params());
    };
    EXPECT_EQ(settings({}).rebake_budget, 0u);  // off by default
    EXPECT_EQ(settings({{"rebake_budget", 1000}}).rebake_budget, 1000u);
    for (const nlohmann::json& bad : {nlohmann::json{{"rebake_budget", -1}},
                                      nlohmann::json{{"rebake_budget", int64_t(1) << 32}},
                                      nlohmann::json{{"rebake_budget", 10}, {"basis", "sg"}, {"order", 2}},
                                      nlohmann::json{{"rebake_budget", 10}, {"basis", "zonal"}}}) {
        try {
            BakedShMethod m;
            m.configure(bad);
            baked_sh_settings(m.params());
            ADD_FAILURE() << "accepted " << bad.dump();
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("rebake_budget"), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace strandlab
