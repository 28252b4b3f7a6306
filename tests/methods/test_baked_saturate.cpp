// baked-sh's `saturate`: a ray's crossings capped where t_fibre^n falls below a transmittance
// floor (methods/baked_sh.h, saturation_cap in methods/bake/baked_sh_bake.h). The cap itself,
// what it does to a bake, the version-4 file that records it, the bake cache's key, and the
// combinations it refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include <glm/gtc/packing.hpp>

#include "methods/bake/baked_sh_bake.h"
#include "methods/error_text.h"
#include "methods/baked_sh.h"
#include "methods/reference/reference_cache.h"
#include "pipeline/core/error.h"
#include "pipeline/core/hair_material.h"
#include "pipeline/core/scene.h"

using namespace strandlab;
namespace fs = std::filesystem;

namespace {

const std::string kSmall = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json";

BakedShSettings settings(const nlohmann::json& overrides) {
    BakedShMethod m;
    m.configure(overrides);
    return baked_sh_settings(m.params());
}

using test::error_of;

fs::path temp_file(const std::string& name) {
    auto dir = fs::temp_directory_path() / "strandlab_test_baked_saturate";
    fs::create_directories(dir);
    return dir / name;
}

}  // namespace

TEST(BakedSaturate, TheCapIsTheCrossingsWhereTheFibreFallsBelowTheFloor) {
    // 0.5^9 = 1/512: nine crossings of a half-passing fibre reach the floor 1/512.
    EXPECT_NEAR(saturation_cap(1.f / 512.f, 0.5f), 9.f, 1e-5f);
    EXPECT_NEAR(saturation_cap(0.5f / 255.f, 0.3462f), std::log(0.5f / 255.f) / std::log(0.3462f), 1e-5f);
    EXPECT_TRUE(std::isinf(saturation_cap(0.f, 0.5f)));   // off
    EXPECT_TRUE(std::isinf(saturation_cap(0.01f, 1.f)));  // a fibre that passes everything
    EXPECT_EQ(saturation_cap(0.01f, 0.f), 1.f);           // an opaque fibre: one crossing blocks
    EXPECT_EQ(saturation_cap(0.4f, 0.3f), 1.f);           // one crossing is already below the floor

    BakedShSettings s;
    s.miss_bias = 4.f;
    s.mesh_crossings = 8.f;
    EXPECT_EQ(ray_value({20, false}, s, 9.f), 9.f);
    EXPECT_EQ(ray_value({3, false}, s, 9.f), 3.f);
    EXPECT_EQ(ray_value({2, true}, s, 9.f), 9.f);   // 2 + 8 mesh crossings, capped
    EXPECT_EQ(ray_value({0, false}, s, 9.f), -4.f); // a miss keeps -miss_bias
    EXPECT_EQ(ray_value({20, false}, s), 20.f);     // no cap by default
}

TEST(BakedSaturate, CappedRaysBoundTheBakeAndAFloorNoRayReachesChangesNothing) {
    Scene scene = load_scene(kSmall, {"grooms[0].procedural.strands=256"});
    SceneAssets assets = load_assets(scene);
    const float t = fibre_transmittance(scene.grooms[0].material);
    forget_traced_rays();
    const BakedSh plain = bake_baked_sh(scene, assets, settings({{"rays", 16}, {"order", 1}}), nullptr, 0, false);
    // A floor so low that its cap (ln 1e-30 / ln t, about 64 crossings here) exceeds every
    // count of this 256-strand groom: the same coefficients, bit for bit.
    const float deep = 1e-30f;
    ASSERT_GT(saturation_cap(deep, t), 60.f);
    const BakedSh same =
        bake_baked_sh(scene, assets, settings({{"rays", 16}, {"order", 1}, {"saturate", deep}}), nullptr, 0, false);
    EXPECT_EQ(same.coeffs, plain.coeffs);
    EXPECT_EQ(same.saturate, deep);

    // Floor 0.3 (about one crossing of this dark hair), misses at 0: order 1 stores
    // c0 = (4 pi / rays) sum_i v_i Y_0, so no vertex can exceed 4 pi Y_0 cap = sqrt(4 pi) cap,
    // and capping only lowers values: c0 never rises.
    const float floor = 0.3f, cap = saturation_cap(floor, t);
    const BakedSh plain0 =
        bake_baked_sh(scene, assets, settings({{"rays", 16}, {"order", 1}, {"miss_bias", 0.0}}), nullptr, 0, false);
    const BakedSh capped = bake_baked_sh(
        scene, assets, settings({{"rays", 16}, {"order", 1}, {"miss_bias", 0.0}, {"saturate", floor}}), nullptr, 0,
        false);
    ASSERT_EQ(capped.coeffs.size(), plain0.coeffs.size());
    const float bound = std::sqrt(4.f * float(M_PI)) * cap;
    uint64_t lowered = 0, above_bound_uncapped = 0;
    for (size_t v = 0; v < plain0.coeffs.size(); ++v) {
        const float a = glm::unpackHalf1x16(plain0.coeffs[v]), b = glm::unpackHalf1x16(capped.coeffs[v]);
        EXPECT_LE(b, a + 1e-3f * std::abs(a)) << "vertex " << v;
        EXPECT_LE(b, bound * (1.f + 1e-3f)) << "vertex " << v;
        lowered += b < a;
        above_bound_uncapped += a > bound;
    }
    // The groom is dense enough that the cap matters: without it many vertices exceed the bound.
    EXPECT_GT(above_bound_uncapped, plain0.coeffs.size() / 20);
    EXPECT_GT(lowered, above_bound_uncapped / 2);
    forget_traced_rays();
}

TEST(BakedSaturate, TheFileRecordsTheFloorAndOlderFilesAreUncapped) {
    Scene scene = load_scene(kSmall, {"grooms[0].procedural.strands=16"});
    SceneAssets assets = load_assets(scene);
    forget_traced_rays();
    BakedSh b = bake_baked_sh(scene, assets, settings({{"rays", 4}, {"saturate", 0.00196}}), nullptr, 0, false);
    forget_traced_rays();
    const fs::path file = temp_file("v4.bsh");
    write_baked_sh(file, b);
    const BakedSh r = read_baked_sh(file);
    EXPECT_EQ(r.saturate, 0.00196f);
    EXPECT_EQ(r.coeffs, b.coeffs);

    // The same file as version 3 wrote it (no saturate field): loads uncapped.
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    const size_t at = 52;  // magic 8, 5 u32, basis/window/lobes, sharpness, miss_bias, mesh_crossings
    float stored;
    std::memcpy(&stored, bytes.data() + at, 4);
    ASSERT_EQ(stored, 0.00196f);
    std::string v3 = bytes.substr(0, at) + bytes.substr(at + 4);
    const uint32_t three = 3;
    std::memcpy(v3.data() + 8, &three, 4);
    const fs::path old = temp_file("v3.bsh");
    std::ofstream(old, std::ios::binary | std::ios::trunc).write(v3.data(), std::streamsize(v3.size()));
    const BakedSh o = read_baked_sh(old);
    EXPECT_EQ(o.saturate, 0.f);
    EXPECT_EQ(o.coeffs, b.coeffs);

    // A floor outside [0, 1) in the header: an error naming the file.
    std::string bad = bytes;
    const float one = 1.5f;
    std::memcpy(bad.data() + at, &one, 4);
    std::ofstream(old, std::ios::binary | std::ios::trunc).write(bad.data(), std::streamsize(bad.size()));
    const std::string e = error_of([&] { read_baked_sh(old); });
    EXPECT_EQ(e.rfind(old.string() + ":", 0), 0u) << e;
    EXPECT_NE(e.find("saturate 1.5"), std::string::npos) << e;
}

TEST(BakedSaturate, ACappedBakeIsItsOwnCacheEntry) {
    Scene scene = load_scene(kSmall, {"grooms[0].procedural.strands=16"});
    SceneAssets assets = load_assets(scene);
    const fs::path dir = fs::temp_directory_path() / "strandlab_test_baked_saturate_cache";
    fs::remove_all(dir);
    const fs::path plain = cached_baked_sh(scene, assets, settings({{"rays", 4}}), 2, dir, "small");
    const fs::path capped = cached_baked_sh(scene, assets, settings({{"rays", 4}, {"saturate", 0.05}}), 2, dir, "small");
    EXPECT_NE(plain, capped);
    EXPECT_EQ(read_baked_sh(plain).saturate, 0.f);
    EXPECT_EQ(read_baked_sh(capped).saturate, 0.05f);
    EXPECT_EQ(cached_baked_sh(scene, assets, settings({{"rays", 4}, {"saturate", 0.05}}), 2, dir, "small"), capped);
    fs::remove_all(dir);
}

TEST(BakedSaturate, BadValuesAndTheGpuRebakeAreClearErrors) {
    EXPECT_NE(error_of([] { settings({{"saturate", -0.1}}); }).find("saturate"), std::string::npos);
    EXPECT_NE(error_of([] { settings({{"saturate", 0.9}}); }).find("saturate"), std::string::npos);
    const std::string e = error_of([] { settings({{"saturate", 0.01}, {"rebake_budget", 100}}); });
    EXPECT_NE(e.find("rebake_budget"), std::string::npos) << e;
    EXPECT_NE(e.find("saturate"), std::string::npos) << e;
    EXPECT_NO_THROW(settings({{"saturate", 0.01}}));
    EXPECT_EQ(settings({}).saturate, 0.f);  // the shipped method is uncapped
}
