// baked-sh's bases (parameter `basis`, shaders/methods/baked_basis.h): the bake's fits
// (methods/bake/baked_basis_fit.h), SH windows, the version-3 file, the bake cache key,
// parameter errors, and the GPU lookup against the CPU evaluation on lavapipe.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include <glm/gtc/packing.hpp>

#include "methods/bake/baked_basis_fit.h"
#include "methods/bake/baked_sh_bake.h"
#include "methods/error_text.h"
#include "methods/offline_services.h"
#include "methods/reference/commands.h"
#include "methods/baked_sh.h"
#include "methods/reference/reference_cache.h"
#include "methods/reference/sampling.h"
#include "methods/reference/visibility_reference.h"
#include "pipeline/core/error.h"
#include "pipeline/core/hair_material.h"
#include "pipeline/renderer.h"

namespace strandlab {
namespace {

namespace fs = std::filesystem;
using namespace shader;

const std::string kSmall = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json";

fs::path temp_file(const std::string& name) {
    auto dir = fs::temp_directory_path() / "strandlab_test_baked_basis";
    fs::create_directories(dir);
    return dir / name;
}

using test::error_of;

BakedShSettings settings(const nlohmann::json& overrides) {
    BakedShMethod m;
    m.configure(overrides);
    return baked_sh_settings(m.params());
}

// The fit of f over `n` of the bake's stratified directions, tangent t (zonal).
template <typename F>
std::vector<float> fit(const BakedShSettings& s, uint32_t n, const glm::vec3& t, F f) {
    std::vector<glm::vec3> d(n);
    std::vector<float> v(n);
    for (uint32_t i = 0; i < n; ++i) {
        d[i] = stratified_direction(i, n, 5, 2);
        v[i] = f(d[i]);
    }
    BakedBasisFit fitter(s);
    std::vector<float> c(BAKED_MAX_COEFFS, 0.f);
    fitter.fit(d.data(), v.data(), n, t, c.data());
    return c;
}

float eval(const BakedShSettings& s, std::vector<float> c, const glm::vec3& d, const glm::vec3& t) {
    return baked_eval(s.basis, s.basis == BAKED_BASIS_SG ? s.lobes : s.order, s.sharpness, c.data(), d, t);
}

std::vector<glm::vec3> test_directions(int n) {
    std::vector<glm::vec3> out;
    Rng rng(4, 5, 6);
    for (int i = 0; i < n; ++i) out.push_back(sample_uniform_sphere(rng.uniform2()));
    return out;
}

const glm::vec3 kTangent = glm::normalize(glm::vec3(1, 2, 3));

// ---- fits ----

TEST(BakedBasisFit, ShIsTheOriginalProjection) {
    // The default basis must bake exactly what the method always baked (goldens unchanged).
    auto f = [](const glm::vec3& d) { return d.z < 0.2f ? 3.f + d.x : -6.f; };
    for (uint32_t order : {1u, 2u, 3u}) {
        const auto c = fit(settings({{"order", order}}), 64, kTangent, f);
        std::vector<float> ref(order * order, 0.f);
        for (uint32_t i = 0; i < 64; ++i) {
            const glm::vec3 d = stratified_direction(i, 64, 5, 2);
            sh_accumulate(order, d, f(d), float(4.0 * M_PI / 64), ref.data());
        }
        for (uint32_t k = 0; k < order * order; ++k) EXPECT_EQ(c[k], ref[k]) << order << " " << k;
        // The lookup's factored polynomials against sh_basis's: the same up to rounding.
        for (auto& d : test_directions(20))
            EXPECT_NEAR(std::max(eval(settings({{"order", order}}), c, d, kTangent), 0.f),
                        sh_eval_clamped(order, ref.data(), d), 1e-5f);
    }
}

TEST(BakedBasisFit, WindowFactorsAreSloansHanningAndLanczos) {
    EXPECT_EQ(sh_window_factor(BAKED_WINDOW_NONE, 3, 2), 1.f);
    EXPECT_EQ(sh_window_factor(BAKED_WINDOW_HANNING, 3, 0), 1.f);
    EXPECT_NEAR(sh_window_factor(BAKED_WINDOW_HANNING, 3, 1), 0.75f, 1e-6f);
    EXPECT_NEAR(sh_window_factor(BAKED_WINDOW_HANNING, 3, 2), 0.25f, 1e-6f);
    EXPECT_NEAR(sh_window_factor(BAKED_WINDOW_HANNING, 2, 1), 0.5f, 1e-6f);
    EXPECT_NEAR(sh_window_factor(BAKED_WINDOW_LANCZOS, 3, 1), std::sin(M_PI / 3) / (M_PI / 3), 1e-6f);
    EXPECT_NEAR(sh_window_factor(BAKED_WINDOW_LANCZOS, 3, 2), std::sin(2 * M_PI / 3) / (2 * M_PI / 3), 1e-6f);
    // Applied per band at projection: band l of the windowed fit is the plain one times w_l.
    auto f = [](const glm::vec3& d) { return d.z > 0.6f ? 8.f : 0.f; };
    const auto plain = fit(settings({{"order", 3}}), 256, kTangent, f);
    const auto hann = fit(settings({{"order", 3}, {"window", "hanning"}}), 256, kTangent, f);
    const int band[9] = {0, 1, 1, 1, 2, 2, 2, 2, 2};
    for (int k = 0; k < 9; ++k) EXPECT_FLOAT_EQ(hann[k], plain[k] * sh_window_factor(BAKED_WINDOW_HANNING, 3, band[k]));
}

TEST(BakedBasisFit, WindowingReducesTheRingingOfAStep) {
    // 8 crossings in a cap around +z (an occluder), none elsewhere: order-3 SH overshoots
    // below zero around it. Either window must lift the minimum.
    auto step = [](const glm::vec3& d) { return d.z > 0.5f ? 8.f : 0.f; };
    auto min_of = [&](const char* window) {
        const BakedShSettings s = settings({{"order", 3}, {"window", window}});
        const auto c = fit(s, 16384, kTangent, step);
        float lo = 1e9f;
        for (auto& d : test_directions(4000)) lo = std::min(lo, eval(s, c, d, kTangent));
        return lo;
    };
    const float none = min_of("none"), hanning = min_of("hanning"), lanczos = min_of("lanczos");
    ASSERT_LT(none, -0.5f);
    EXPECT_GT(hanning, none + 0.3f) << none << " " << hanning;
    EXPECT_GT(lanczos, none + 0.2f) << none << " " << lanczos;
}

TEST(BakedBasisFit, SgReproducesAConstantExactly) {
    for (uint32_t lobes : {1u, 4u, 8u, 16u}) {
        for (float sharpness : {2.f, 8.f}) {
            const BakedShSettings s = settings({{"basis", "sg"}, {"lobes", lobes}, {"sharpness", sharpness}});
            const auto c = fit(s, 16, kTangent, [](const glm::vec3&) { return 2.5f; });
            for (auto& d : test_directions(30)) EXPECT_NEAR(eval(s, c, d, kTangent), 2.5f, 2e-3f) << lobes << " " << sharpness;
            // The coefficients themselves: all in the constant, except where wide, many lobes
            // nearly span the constant (16 at sharpness 2: G is ill-conditioned, and the
            // rounding splits it between them; the sum above stays exact).
            if (lobes < 16 || sharpness > 2.f) {
                EXPECT_NEAR(c[0], 2.5f, 2e-3f) << lobes << " " << sharpness;
                for (uint32_t k = 1; k <= lobes; ++k) EXPECT_NEAR(c[k], 0.f, 2e-3f);
            }
        }
    }
}

TEST(BakedBasisFit, SgRecoversItsOwnLobes) {
    // A constant plus two of the basis's lobes: the continuous L2 fit converges to it.
    const BakedShSettings s = settings({{"basis", "sg"}});
    auto f = [&](const glm::vec3& d) {
        return 1.f + 3.f * baked_sg_lobe(2, 8, 4.f, d) - 2.f * baked_sg_lobe(5, 8, 4.f, d);
    };
    const auto c = fit(s, 65536, kTangent, f);
    EXPECT_NEAR(c[0], 1.f, 0.05f);
    EXPECT_NEAR(c[3], 3.f, 0.1f);
    EXPECT_NEAR(c[6], -2.f, 0.1f);
    for (auto& d : test_directions(30)) EXPECT_NEAR(eval(s, c, d, kTangent), f(d), 0.05f);
}

TEST(BakedBasisFit, ZonalReproducesAFunctionOfTheTangentAngleExactly) {
    // A cubic in x = dot(d, t): order 4 (degrees 0-3) holds it, so the least-squares fit of
    // 64 samples reproduces it everywhere; order 2 cannot.
    auto f = [](const glm::vec3& d) {
        const float x = glm::dot(d, kTangent);
        return 2.f + 3.f * x - 1.5f * x * x + 0.5f * x * x * x;
    };
    const BakedShSettings s4 = settings({{"basis", "zonal"}, {"order", 4}});
    const auto c = fit(s4, 64, kTangent, f);
    for (auto& d : test_directions(50)) EXPECT_NEAR(eval(s4, c, d, kTangent), f(d), 1e-3f);
    const BakedShSettings s2 = settings({{"basis", "zonal"}, {"order", 2}});
    const auto c2 = fit(s2, 64, kTangent, f);
    float worst = 0.f;
    for (auto& d : test_directions(50)) worst = std::max(worst, std::abs(eval(s2, c2, d, kTangent) - f(d)));
    EXPECT_GT(worst, 0.1f);
    // Rotation invariant about t; signed along it (root to tip is +t).
    const glm::vec3 side = glm::normalize(glm::cross(kTangent, glm::vec3(0, 0, 1)));
    const glm::vec3 side2 = glm::cross(kTangent, side);
    EXPECT_NEAR(eval(s4, c, side, kTangent), eval(s4, c, side2, kTangent), 1e-5f);
    EXPECT_GT(eval(s4, c, kTangent, kTangent), eval(s4, c, -kTangent, kTangent) + 1.f);
}

TEST(BakedBasisBake, ReusedRaysGiveTheSameBakeAsAFreshTrace) {
    // Bakes that differ only in the fit reuse the previous bake's rays: each must equal its
    // bake from a fresh trace, and a different ray set (seed) must not reuse them.
    Scene scene = load_scene(kSmall, {"grooms[0].procedural.strands=64"});
    SceneAssets assets = load_assets(scene);
    const nlohmann::json bases[] = {{{"rays", 8}, {"order", 3}},
                                    {{"rays", 8}, {"basis", "sg"}, {"lobes", 5}},
                                    {{"rays", 8}, {"basis", "zonal"}, {"order", 4}, {"miss_bias", 2.0}}};
    std::vector<BakedSh> fresh;
    for (const auto& p : bases) {
        forget_traced_rays();
        fresh.push_back(bake_baked_sh(scene, assets, settings(p), nullptr, 0, false));
    }
    forget_traced_rays();
    BakeStats first;
    bake_baked_sh(scene, assets, settings(bases[0]), &first, 0, false);
    for (size_t i = 0; i < std::size(bases); ++i) {
        BakeStats st;
        const BakedSh again = bake_baked_sh(scene, assets, settings(bases[i]), &st, 0, false);
        EXPECT_EQ(again.coeffs, fresh[i].coeffs) << bases[i].dump();
        EXPECT_EQ(st.trace_s, first.trace_s);  // reused, not traced again
        EXPECT_EQ(st.crossings, first.crossings);
    }
    BakeStats other;
    nlohmann::json p = bases[0];
    p["seed"] = 2;
    const BakedSh seeded = bake_baked_sh(scene, assets, settings(p), &other, 0, false);
    EXPECT_NE(other.trace_s, first.trace_s);
    EXPECT_NE(seeded.coeffs, fresh[0].coeffs);
    forget_traced_rays();
}

// ---- parameters ----

TEST(BakedBasisSettings, DefaultIsUnwindowedSh) {
    const BakedShSettings s = settings(nlohmann::json::object());
    EXPECT_EQ(s.basis, BAKED_BASIS_SH);
    EXPECT_EQ(s.window, BAKED_WINDOW_NONE);
    EXPECT_EQ(s.order, 2u);
    EXPECT_EQ(settings({{"basis", "sg"}}).order, 0u);
    EXPECT_EQ(settings({{"basis", "sg"}}).lobes, 8u);
}

TEST(BakedBasisSettings, BadParametersAreClearErrors) {
    const struct {
        nlohmann::json params;
        const char* word;
    } cases[] = {
        {{{"basis", "wavelet"}}, "must be one of sh | sg | zonal"},
        {{{"window", "hamming"}}, "must be one of none | hanning | lanczos"},
        {{{"basis", "sg"}, {"window", "hanning"}}, "applies to basis sh only"},
        {{{"basis", "zonal"}, {"window", "lanczos"}}, "applies to basis sh only"},
        {{{"basis", "sg"}, {"lobes", 0}}, "'lobes' must be an integer 1..16 (got 0)"},
        {{{"basis", "sg"}, {"lobes", 17}}, "'lobes' must be an integer 1..16 (got 17)"},
        {{{"basis", "sg"}, {"sharpness", 0.1}}, "'sharpness'"},
        {{{"basis", "sg"}, {"order", 3}}, "'order' does not apply to basis sg"},
        {{{"lobes", 4}}, "apply to basis sg only"},
        {{{"basis", "zonal"}, {"sharpness", 2.0}}, "apply to basis sg only"},
        {{{"order", 4}}, "'order' = 4 must be in 1..3 for basis sh"},
        {{{"basis", "zonal"}, {"order", 9}}, "'order' must be an integer 1..8 (got 9)"},
        {{{"basis", "zonal"}, {"order", 6}, {"rays", 4}}, "needs at least 6 rays"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.params.dump());
        const std::string e = error_of([&] { settings(c.params); });
        EXPECT_NE(e.find("method 'baked-sh'"), std::string::npos) << e;
        EXPECT_NE(e.find(c.word), std::string::npos) << e;
    }
    EXPECT_NO_THROW(settings({{"basis", "zonal"}, {"order", 8}}));
    EXPECT_NO_THROW(settings({{"order", 3}, {"window", "lanczos"}}));
}

// ---- the file ----

BakedSh random_bake(const Scene& scene, const SceneAssets& assets, const nlohmann::json& params, uint32_t frame = 0) {
    BakedSh b;
    set_baked_basis(b, settings(params));
    b.rays = 16;
    b.frame = frame;
    b.miss_bias = 6.f;
    b.mesh_crossings = 8.f;
    b.seed = 3;
    b.scene_hash = baked_sh_scene_hash(scene);
    b.geometry_hash = baked_sh_geometry_hash(scene, assets);
    for (auto& g : assets.grooms) b.groom_vertices.push_back(uint32_t(g.vertex_count()));
    Rng rng(2, 2, 2);
    // In [-6, 6]: many reconstructions negative (clamped), sg sums of 8 lobes not all saturated.
    for (uint64_t i = 0; i < b.vertex_count() * b.coefficient_count(); ++i)
        b.coeffs.push_back(glm::packHalf1x16(12.f * rng.uniform() - 6.f));
    return b;
}

std::string read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {(std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::string& s) {
    std::ofstream(p, std::ios::binary | std::ios::trunc).write(s.data(), std::streamsize(s.size()));
}

TEST(BakedBasisFile, Version4RoundTripOfEveryBasis) {
    Scene scene = load_scene(kSmall, {"grooms[0].procedural.strands=32"});
    SceneAssets assets = load_assets(scene);
    const nlohmann::json bases[] = {
        {{"order", 3}, {"window", "hanning"}},
        {{"basis", "sg"}, {"lobes", 12}, {"sharpness", 6.0}},
        {{"basis", "zonal"}, {"order", 5}},
    };
    for (const auto& p : bases) {
        SCOPED_TRACE(p.dump());
        const BakedSh b = random_bake(scene, assets, p, p.value("basis", "sh") == "zonal" ? 0u : FRAME_ALL);
        const fs::path file = temp_file("v4.bsh");
        write_baked_sh(file, b);
        const std::string bytes = read_bytes(file);
        EXPECT_EQ(bytes.substr(8, 4), std::string("\x04\0\0\0", 4));
        const BakedSh r = read_baked_sh(file);
        EXPECT_EQ(r.basis, b.basis);
        EXPECT_EQ(r.order, b.order);
        EXPECT_EQ(r.window, b.window);
        EXPECT_EQ(r.lobes, b.lobes);
        EXPECT_EQ(r.sharpness, b.sharpness);
        EXPECT_EQ(r.frame, b.frame);
        EXPECT_EQ(r.coeffs, b.coeffs);
        EXPECT_EQ(r.bytes_per_vertex(), 2u * b.coefficient_count());
        EXPECT_NO_THROW(check_baked_sh(r, scene, assets, file.string()));
    }
    EXPECT_EQ(random_bake(scene, assets, {{"basis", "sg"}}).bytes_per_vertex(), 18u);
    EXPECT_EQ(random_bake(scene, assets, {{"basis", "zonal"}, {"order", 4}}).bytes_per_vertex(), 8u);
}

TEST(BakedBasisFile, Version2FileLoadsAsSh) {
    // A version-2 file as the previous build wrote it (frame field, no basis fields).
    Scene scene = load_scene(kSmall, {"grooms[0].procedural.strands=32"});
    SceneAssets assets = load_assets(scene);
    const BakedSh b = random_bake(scene, assets, {{"order", 3}});
    std::string v2;
    auto put = [&](const auto& v) { v2.append(reinterpret_cast<const char*>(&v), sizeof v); };
    v2.append("SLBAKSH\0", 8);
    put(uint32_t(2)), put(b.order), put(b.coefficient_count()), put(b.rays), put(uint32_t(FRAME_TRANSPORT));
    put(b.miss_bias), put(b.mesh_crossings), put(b.seed), put(b.vertex_count()), put(b.bake_s);
    v2.append(b.scene_hash.data(), 16);
    put(b.geometry_hash), put(uint32_t(b.groom_vertices.size()));
    for (uint32_t n : b.groom_vertices) put(n);
    v2.append(reinterpret_cast<const char*>(b.coeffs.data()), b.coeffs.size() * 2);
    const fs::path file = temp_file("v2.bsh");
    write_bytes(file, v2);
    const BakedSh r = read_baked_sh(file);
    EXPECT_EQ(r.basis, BAKED_BASIS_SH);
    EXPECT_EQ(r.window, BAKED_WINDOW_NONE);
    EXPECT_EQ(r.order, 3u);
    EXPECT_EQ(r.frame, FRAME_TRANSPORT);
    EXPECT_EQ(r.coeffs, b.coeffs);
    EXPECT_EQ(r.rays, b.rays);
}

TEST(BakedBasisFile, InvalidBasisFieldsAreErrorsNamingTheFile) {
    Scene scene = load_scene(kSmall, {"grooms[0].procedural.strands=8"});
    SceneAssets assets = load_assets(scene);
    const fs::path file = temp_file("bad_basis.bsh");
    BakedSh sg = random_bake(scene, assets, {{"basis", "sg"}});
    sg.window = BAKED_WINDOW_HANNING;
    EXPECT_NE(error_of([&] { write_baked_sh(file, sg); }).find("windows are for sh only"), std::string::npos);
    BakedSh zonal = random_bake(scene, assets, {{"basis", "zonal"}}, FRAME_ROOT_SKIN);
    EXPECT_NE(error_of([&] { write_baked_sh(file, zonal); }).find("follows the tangent"), std::string::npos);

    write_baked_sh(file, random_bake(scene, assets, {{"basis", "sg"}}));
    const std::string bytes = read_bytes(file);
    auto patched = [&](size_t at, uint32_t v) {
        std::string b = bytes;
        std::memcpy(b.data() + at, &v, 4);
        return b;
    };
    const struct {
        std::string bytes;
        const char* word;
    } cases[] = {
        {patched(28, 7), "unknown basis 7"},     // basis
        {patched(32, 1), "windows are for sh only"},  // window on sg
        {patched(36, 40), "40 lobes"},          // lobes
        {patched(40, 0), "sharpness 0"},        // sharpness +0.0
        {patched(16, 10), "coefficients per vertex"},  // count
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.word);
        write_bytes(file, c.bytes);
        const std::string e = error_of([&] { read_baked_sh(file); });
        EXPECT_EQ(e.rfind(file.string() + ":", 0), 0u) << e;
        EXPECT_NE(e.find(c.word), std::string::npos) << e;
    }
}

TEST(BakedBasisCache, KeyHoldsTheBasisAndItsParameters) {
    Scene scene = load_scene(kSmall, {"grooms[0].procedural.strands=32"});
    SceneAssets assets = load_assets(scene);
    const fs::path dir = fs::temp_directory_path() / "strandlab_test_baked_basis_cache";
    fs::remove_all(dir);
    auto cached = [&](const nlohmann::json& p) {
        nlohmann::json q = p;
        q["rays"] = 8;
        return cached_baked_sh(scene, assets, settings(q), 3, dir, "small");
    };
    const fs::path sh2 = cached({}), sh3 = cached({{"order", 3}}), hann = cached({{"order", 3}, {"window", "hanning"}}),
                   lanc = cached({{"order", 3}, {"window", "lanczos"}}), sg = cached({{"basis", "sg"}}),
                   sg4 = cached({{"basis", "sg"}, {"lobes", 4}}), sgs = cached({{"basis", "sg"}, {"sharpness", 8.0}}),
                   z2 = cached({{"basis", "zonal"}}), z4 = cached({{"basis", "zonal"}, {"order", 4}});
    const std::set<fs::path> all{sh2, sh3, hann, lanc, sg, sg4, sgs, z2, z4};
    EXPECT_EQ(all.size(), 9u);
    EXPECT_EQ(cached({{"basis", "sg"}}), sg);  // reused
    EXPECT_EQ(read_baked_sh(hann).window, BAKED_WINDOW_HANNING);
    EXPECT_EQ(read_baked_sh(sg4).lobes, 4u);
    EXPECT_EQ(read_baked_sh(sgs).sharpness, 8.f);
    EXPECT_EQ(read_baked_sh(z4).basis, BAKED_BASIS_ZONAL);
    EXPECT_EQ(read_baked_sh(z4).order, 4u);
    // A windowed bake is its own bake, not a rescaled truncation of the plain one.
    EXPECT_THROW(truncate_baked_sh(read_baked_sh(hann), 2), Error);
    EXPECT_THROW(truncate_baked_sh(read_baked_sh(sg), 1), Error);
    fs::remove_all(dir);
}

// ---- the GPU lookup against the CPU ----

struct Rendered {
    std::vector<uint32_t> vis;
    nlohmann::json report;
};

Rendered render(const Scene& scene, const SceneAssets& assets, const nlohmann::json& params) {
    gpu::Context ctx({"", true});
    RenderOptions opt;
    opt.warmup_frames = 0;
    opt.timed_frames = 1;
    BakedShMethod m;
    m.configure(params);
    Renderer r(ctx, scene, assets, m, opt);
    r.run_frame(0);
    Rendered out{gpu::download<uint32_t>(ctx, r.resources().get("light_visibility")), m.report()};
    EXPECT_EQ(ctx.validation_messages, 0);
    return out;
}

// Compares every 5th vertex's GPU visibility with baked_eval_clamped; `frames` (per vertex,
// empty: world) turns the light direction into the bake's frame as the lookup does.
void expect_gpu_matches_cpu(const Scene& scene, const SceneAssets& assets, const BakedSh& b,
                            const std::vector<glm::vec4>& frames = {}) {
    // One file per test and basis: ctest runs the tests of this file in parallel processes.
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name() + ("_" + baked_basis_description(b));
    for (char& ch : name) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
    const fs::path file = temp_file(name + ".bsh");
    write_baked_sh(file, b);
    const Rendered out = render(scene, assets, {{"file", file.string()}});
    EXPECT_EQ(out.report["bytes_per_vertex"].get<uint64_t>(), 2u * b.coefficient_count());
    EXPECT_EQ(out.report["baked"]["basis"].get<std::string>(), baked_basis_name(b.basis));
    const auto lights = frame_lights(scene, 0.f);
    const uint32_t stride = (uint32_t(lights.size()) + 3) / 4;
    const float t_fibre = fibre_transmittance(scene.grooms[0].material);
    const Groom& g = assets.grooms[0];
    int clamped = 0, checked = 0;
    for (uint32_t s = 0; s < g.strand_count(); ++s) {
        const uint32_t root = g.strand_offsets[s], end = g.strand_offsets[s + 1];
        for (uint32_t v = root; v < end; v += 5) {
            const glm::vec3 t = baked_tangent(g.positions[v > root ? v - 1 : v], g.positions[v + 1 < end ? v + 1 : v]);
            for (uint32_t l = 0; l < lights.size(); ++l) {
                if (lights[l].radiance_shadows.w == 0.f) continue;
                const glm::vec3 wi = uint32_t(lights[l].direction_type.w) % 256 == LIGHT_DIRECTIONAL
                                         ? -glm::vec3(lights[l].direction_type)
                                         : glm::normalize(glm::vec3(lights[l].position_cos) - g.positions[v]);
                const glm::vec3 d = frames.empty() ? wi : quat_rotate_inverse(frames[v], wi);
                const float n = baked_eval_clamped(b, v, d, t);
                clamped += n == 0.f;
                const float expect = transmittance_from_crossings(n, t_fibre);
                const float got = float((out.vis[v * stride + l / 4] >> (8 * (l % 4))) & 255u) / 255.f;
                ASSERT_NEAR(got, expect, 1.5f / 255.f) << baked_basis_description(b) << " vertex " << v << " light " << l;
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 200);
    EXPECT_GT(clamped, 20) << baked_basis_description(b);
}

const std::vector<std::string> kRenderOverrides = {"resolution=64,64", "grooms[0].procedural.strands=256"};

TEST(BakedBasisRender, GpuLookupMatchesTheCpuForEveryBasis) {
    Scene scene = load_scene(kSmall, kRenderOverrides);
    SceneAssets assets = load_assets(scene);
    for (const nlohmann::json& p : {nlohmann::json{{"order", 3}, {"window", "lanczos"}},
                                    nlohmann::json{{"basis", "sg"}},
                                    nlohmann::json{{"basis", "sg"}, {"lobes", 16}, {"sharpness", 12.0}},
                                    nlohmann::json{{"basis", "zonal"}, {"order", 6}}}) {
        SCOPED_TRACE(p.dump());
        expect_gpu_matches_cpu(scene, assets, random_bake(scene, assets, p));
    }
}

TEST(BakedBasisRender, SgTurnsTheLightIntoTheStrandFrame) {
    // A skinned scene's strand frame is the skinned root TBN: at frame 0 (the rest pose) the
    // lookup must turn the light by the rest frames, as the bake projected.
    Scene scene = load_scene(kSmall, {"resolution=64,64", "grooms[0].procedural.strands=256", "effects=[\"skinning\"]"});
    SceneAssets assets = load_assets(scene);
    const uint32_t flags = baked_sh_frame_flags(scene, BakedShFrame::Strand);
    ASSERT_EQ(flags, FRAME_ROOT_SKIN);
    const auto frames = strand_rest_frames(strand_frame_table(scene, assets, flags), assets);
    expect_gpu_matches_cpu(scene, assets, random_bake(scene, assets, {{"basis", "sg"}}, flags), frames);
}

TEST(BakedBasisRender, BakedBasesRenderWithTheirBytesPerVertex) {
    // In-process bakes of each basis: finite visibility, report of the basis and its size.
    install_offline_side();
    Scene scene = load_scene(kSmall, kRenderOverrides);
    SceneAssets assets = load_assets(scene);
    const struct {
        nlohmann::json params;
        uint64_t bytes;
    } cases[] = {
        {{{"rays", 16}, {"order", 3}, {"window", "hanning"}}, 18},
        {{{"rays", 16}, {"basis", "sg"}, {"lobes", 4}}, 10},
        {{{"rays", 16}, {"basis", "zonal"}, {"order", 3}}, 6},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.params.dump());
        const Rendered out = render(scene, assets, c.params);
        EXPECT_EQ(out.report["bytes_per_vertex"].get<uint64_t>(), c.bytes);
        uint64_t shadowed = 0;
        for (uint32_t w : out.vis) shadowed += (w & 255u) < 250u;
        EXPECT_GT(shadowed, 100u);  // the bake found occluders
    }
}

}  // namespace
}  // namespace strandlab
