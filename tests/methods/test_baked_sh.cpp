// baked-sh: SH projection and clamping, crossing counts, the baked file, the bake's
// geometry, and renders on lavapipe (validation on).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <glm/gtc/packing.hpp>

#include "methods/bake/baked_sh_bake.h"
#include "methods/error_text.h"
#include "methods/offline_services.h"
#include "methods/reference/commands.h"
#include "methods/baked_sh.h"
#include "methods/reference/sampling.h"
#include "methods/reference/visibility_reference.h"
#include "pipeline/core/error.h"
#include "pipeline/core/hair_material.h"
#include "pipeline/renderer.h"

namespace strandlab {
namespace {

const std::string kSmall = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json";

std::filesystem::path temp_file(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() / "strandlab_test_baked_sh";
    std::filesystem::create_directories(dir);
    return dir / name;
}

// SH coefficients of f over `n` stratified directions (the bake's projection).
template <typename F>
std::vector<float> project(uint32_t order, uint32_t n, F f) {
    std::vector<float> c(order * order, 0.f);
    for (uint32_t i = 0; i < n; ++i) {
        glm::vec3 d = stratified_direction(i, n, 7, 3);
        sh_accumulate(order, d, f(d), float(4.0 * M_PI / n), c.data());
    }
    return c;
}

float unclamped(uint32_t order, const std::vector<float>& c, const glm::vec3& d) {
    float y[9];
    sh_basis(order, d, y);
    float n = 0.f;
    for (uint32_t k = 0; k < order * order; ++k) n += c[k] * y[k];
    return n;
}

std::vector<glm::vec3> test_directions(int n) {
    std::vector<glm::vec3> out;
    Rng rng(1, 2, 3);
    for (int i = 0; i < n; ++i) out.push_back(sample_uniform_sphere(rng.uniform2()));
    return out;
}

TEST(BakedShProjection, ConstantReconstructsTheConstant) {
    // Orders 1 and 2 exactly (antithetic directions cancel L1), order 3 up to MC noise.
    for (uint32_t order : {1u, 2u}) {
        auto c = project(order, 64, [](const glm::vec3&) { return 2.5f; });
        for (auto& d : test_directions(50)) EXPECT_NEAR(sh_eval_clamped(order, c.data(), d), 2.5f, 1e-5f) << order;
    }
    auto c = project(3, 4096, [](const glm::vec3&) { return 2.5f; });
    for (auto& d : test_directions(50)) EXPECT_NEAR(sh_eval_clamped(3, c.data(), d), 2.5f, 1e-2f);
}

TEST(BakedShProjection, LinearFunctionReconstructsWithOrder2) {
    auto c = project(2, 16384, [](const glm::vec3& d) { return 1.f + d.z + 0.5f * d.x; });
    for (auto& d : test_directions(50)) EXPECT_NEAR(sh_eval_clamped(2, c.data(), d), 1.f + d.z + 0.5f * d.x, 1e-2f);
    // Order 3 adds nothing to a linear function: the band-2 coefficients vanish.
    auto c3 = project(3, 16384, [](const glm::vec3& d) { return 1.f + d.z; });
    for (int k = 4; k < 9; ++k) EXPECT_NEAR(c3[k], 0.f, 2e-2f) << k;
}

TEST(BakedShProjection, DirectionsAreStratifiedOnTheSphere) {
    // Each of n directions lies in its own equal-area band of z and is a unit vector.
    const uint32_t n = 32;
    for (uint32_t i = 0; i < n; ++i) {
        glm::vec3 d = stratified_direction(i, n, 11, 1);
        EXPECT_NEAR(glm::length(d), 1.f, 1e-5f);
        EXPECT_LE(d.z, 1.f - 2.f * i / n + 1e-6f);
        EXPECT_GE(d.z, 1.f - 2.f * (i + 1) / n - 1e-6f);
    }
    EXPECT_NE(stratified_direction(3, n, 11, 1), stratified_direction(3, n, 12, 1));  // per-vertex phase
    EXPECT_EQ(stratified_direction(n - 1 - 3, n, 11, 1), -stratified_direction(3, n, 11, 1));  // antithetic
}

TEST(BakedShProjection, RingingIsClampedToNoCrossings) {
    // A step of 8 crossings on the lower hemisphere, nothing above: the L1 reconstruction
    // goes negative straight up, which must read as 0 crossings (transmittance 1, not > 1).
    auto c = project(2, 4096, [](const glm::vec3& d) { return d.z < 0.f ? 8.f : 0.f; });
    const glm::vec3 up(0, 0, 1);
    ASSERT_LT(unclamped(2, c, up), -1.f);
    EXPECT_EQ(sh_eval_clamped(2, c.data(), up), 0.f);
    EXPECT_LE(transmittance_from_crossings(sh_eval_clamped(2, c.data(), up), 0.4f), 1.f);
    EXPECT_GT(sh_eval_clamped(2, c.data(), -up), 6.f);
}

TEST(BakedShSettings, BadParametersAreClearErrors) {
    BakedShMethod m;
    m.configure({{"order", 4}});
    EXPECT_THROW(baked_sh_settings(m.params()), Error);
    // The table refuses these when they are set; baked_sh_settings() checks an edited copy too.
    BakedShMethod m2;
    EXPECT_THROW(m2.configure({{"rays", 0}}), Error);
    EXPECT_THROW(baked_sh_settings(nlohmann::json{{"rays", 0}}), Error);
    BakedShMethod m3;
    EXPECT_THROW(m3.configure({{"miss_bias", -1.0}}), Error);
    BakedShMethod m4;
    EXPECT_THROW(m4.configure({{"rays", "many"}}), Error);
    BakedShMethod m5;
    EXPECT_THROW(m5.configure({{"frame", "local"}}), Error);
    BakedShMethod m6;
    m6.configure(nlohmann::json::object());
    EXPECT_EQ(baked_sh_settings(m6.params()).frame, BakedShFrame::Strand);
}

// Straight strands given by end points (one groom), radius r, no mesh.
void build_strands(Scene& scene, SceneAssets& assets, const std::vector<std::pair<glm::vec3, glm::vec3>>& strands,
                   float r, int segments = 8) {
    GroomDesc desc;
    desc.name = "g";
    desc.material.radius = r;
    scene.grooms.push_back(desc);
    Groom g;
    g.name = "g";
    g.strand_offsets.push_back(0);
    for (auto& [a, b] : strands) {
        for (int i = 0; i <= segments; ++i) g.positions.push_back(glm::mix(a, b, float(i) / segments));
        g.strand_offsets.push_back(uint32_t(g.positions.size()));
    }
    assets.grooms.push_back(std::move(g));
}

TEST(BakedShBake, CountsEachFibreOnceAlongTheWholeRay) {
    Scene scene;
    SceneAssets assets;
    const float r = 1e-3f;
    // Three parallel strands along x at z = 1, 2, 3 cm; a joint (vertex) at x = 0.
    build_strands(scene, assets, {{{-0.1f, 0, 0.01f}, {0.1f, 0, 0.01f}},
                                  {{-0.1f, 0, 0.02f}, {0.1f, 0, 0.02f}},
                                  {{-0.1f, 0, 0.03f}, {0.1f, 0, 0.03f}}}, r, 2);
    EmbreeScene es(scene, assets);
    enable_crossing_counts(es);
    // Through the middle of a segment, through a joint, and off-centre across the tubes.
    for (float x : {0.05f, 0.f}) {
        for (float y : {0.f, 0.5f * r}) {
            RayCrossings c = count_crossings(es, {x, y, 0.f}, {0, 0, 1}, 0.f, {});
            EXPECT_EQ(c.hair, 3u) << x << " " << y;
            EXPECT_FALSE(c.mesh);
        }
    }
    // Leaving strand 0 from its axis: its own tube is skipped, the other two count.
    RayCrossings own = count_crossings(es, {0.05f, 0, 0.01f}, {0, 0, 1}, 0.f, {0, 0});
    EXPECT_EQ(own.hair, 2u);
    RayCrossings miss = count_crossings(es, {0.05f, 0, 0.f}, {0, 0, -1}, 0.f, {});
    EXPECT_TRUE(miss.miss());
    BakedShSettings s;
    s.miss_bias = 0.75f;
    EXPECT_EQ(ray_value(miss, s), -0.75f);
}

TEST(BakedShBake, CrossingsAgreeWithTheExactVisibilityReference) {
    // Random rays from vertices of small.json: the bake's counter and the exact-visibility
    // reference's shadow rays (re-queried hit by hit) see the same fibres and head.
    Scene scene = load_scene(kSmall, {"grooms[0].procedural.strands=512"});
    SceneAssets assets = load_assets(scene);
    EmbreeScene es(scene, assets);
    enable_crossing_counts(es);
    const Groom& g = assets.grooms[0];
    Rng rng(5, 6, 7);
    int agree = 0, total = 0, with_hair = 0;
    for (uint32_t s = 0; s < g.strand_count(); s += 4) {
        for (uint32_t v = g.strand_offsets[s]; v < g.strand_offsets[s + 1]; v += 3) {
            glm::vec3 d = sample_uniform_sphere(rng.uniform2());
            RayCrossings c = count_crossings(es, g.positions[v], d, 4e-5f, {0, s});
            shader::LightGpu light{glm::vec4(-d, float(shader::LIGHT_DIRECTIONAL)), glm::vec4(0.f), glm::vec4(1.f)};
            ShadowRayResult ref = trace_shadow_ray(es, scene, assets, g.positions[v], light, {0, s}, 4e-5f);
            ++total;
            with_hair += ref.crossings_per_groom[0] > 0;
            agree += c.mesh == ref.blocked && (ref.blocked || c.hair == ref.crossings_per_groom[0]);
        }
    }
    ASSERT_GT(with_hair, 20);
    EXPECT_GE(agree, int(0.98 * total)) << agree << " of " << total;
}

TEST(BakedShBake, VertexUnderAStrandSeesMoreCrossingsTowardsIt) {
    Scene scene;
    SceneAssets assets;
    const float r = 1e-3f;
    // Strand 1 lies 3 mm above strand 0 (along +y), both along x.
    build_strands(scene, assets, {{{-0.05f, 0, 0}, {0.05f, 0, 0}}, {{-0.05f, 0.003f, 0}, {0.05f, 0.003f, 0}}}, r);
    BakedShSettings s;
    s.rays = 512;
    s.miss_bias = 0.f;  // with a bias most of the small covered band is clamped away
    BakeStats st;
    BakedSh b = bake_baked_sh(scene, assets, s, &st, 0, false);
    ASSERT_GT(st.crossings, 0u);
    ASSERT_EQ(b.vertex_count(), 18u);
    ASSERT_EQ(b.coeffs.size(), 18u * 4);
    const uint32_t mid = 4;  // middle vertex of strand 0
    float c[4];
    for (int k = 0; k < 4; ++k) c[k] = glm::unpackHalf1x16(b.coeffs[mid * 4 + k]);
    float up = sh_eval_clamped(2, c, {0, 1, 0}), down = sh_eval_clamped(2, c, {0, -1, 0});
    EXPECT_GT(up, down + 0.1f);
    // The covering strand's vertex sees strand 0 below it, symmetrically.
    const uint32_t mid1 = 9 + 4;
    for (int k = 0; k < 4; ++k) c[k] = glm::unpackHalf1x16(b.coeffs[mid1 * 4 + k]);
    EXPECT_GT(sh_eval_clamped(2, c, {0, -1, 0}), sh_eval_clamped(2, c, {0, 1, 0}) + 0.1f);
}

TEST(BakedShBake, PrefixBakeOfAllStrandsEqualsTheFullBake) {
    Scene scene = load_scene(kSmall, {"grooms[0].procedural.strands=128"});
    SceneAssets assets = load_assets(scene);
    BakedShSettings s;
    s.rays = 8;
    BakedSh full = bake_baked_sh(scene, assets, s, nullptr, 0, false);
    BakedSh all = bake_baked_sh_prefix(scene, assets, s, {128});
    EXPECT_EQ(full.coeffs, all.coeffs);
    BakedShSettings s2 = s;
    BakeStats st_full, st_quarter;
    bake_baked_sh(scene, assets, s2, &st_full, 0, false);
    BakedSh quarter = bake_baked_sh_prefix(scene, assets, s, {32}, &st_quarter);
    EXPECT_EQ(quarter.vertex_count(), assets.grooms[0].strand_offsets[32]);
    // Fewer (if wider) strands: fewer crossings per ray on average.
    EXPECT_LT(double(st_quarter.crossings) / st_quarter.rays, double(st_full.crossings) / st_full.rays);
    EXPECT_THROW(bake_baked_sh_prefix(scene, assets, s, {0}), Error);
}

// ---- the baked file ----

BakedSh sample_data(const Scene& scene, const SceneAssets& assets, uint32_t order = 2) {
    BakedSh b;
    b.order = order;
    b.rays = 16;
    b.miss_bias = 0.5f;
    b.mesh_crossings = 8.f;
    b.seed = 9;
    b.bake_s = 1.25;
    b.scene_hash = baked_sh_scene_hash(scene);
    b.geometry_hash = baked_sh_geometry_hash(scene, assets);
    for (auto& g : assets.grooms) b.groom_vertices.push_back(uint32_t(g.vertex_count()));
    Rng rng(1, 1, 1);
    for (uint64_t i = 0; i < b.vertex_count() * b.coefficient_count(); ++i)
        b.coeffs.push_back(glm::packHalf1x16(20.f * rng.uniform() - 10.f));
    return b;
}

using test::error_of;

TEST(BakedShFile, RoundTripAndCorruption) {
    Scene scene = load_scene(kSmall, {"grooms[0].procedural.strands=64"});
    SceneAssets assets = load_assets(scene);
    BakedSh b = sample_data(scene, assets, 3);
    auto file = temp_file("roundtrip.bsh");
    write_baked_sh(file, b);
    BakedSh r = read_baked_sh(file);
    EXPECT_EQ(r.order, 3u);
    EXPECT_EQ(r.rays, 16u);
    EXPECT_EQ(r.miss_bias, 0.5f);
    EXPECT_EQ(r.mesh_crossings, 8.f);
    EXPECT_EQ(r.seed, 9u);
    EXPECT_EQ(r.bake_s, 1.25);
    EXPECT_EQ(r.scene_hash, b.scene_hash);
    EXPECT_EQ(r.geometry_hash, b.geometry_hash);
    EXPECT_EQ(r.groom_vertices, b.groom_vertices);
    EXPECT_EQ(r.coeffs, b.coeffs);
    EXPECT_NO_THROW(check_baked_sh(r, scene, assets, file.string()));

    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto write_bytes = [](const std::filesystem::path& p, const std::string& s) {
        std::ofstream(p, std::ios::binary | std::ios::trunc).write(s.data(), std::streamsize(s.size()));
    };
    auto bad = temp_file("bad.bsh");
    std::string e;
    for (size_t cut : {size_t(4), size_t(40), size_t(90), bytes.size() - 1}) {
        write_bytes(bad, bytes.substr(0, cut));
        std::string e = error_of([&] { read_baked_sh(bad); });
        EXPECT_EQ(e.rfind(bad.string(), 0), 0u) << cut << ": " << e;
    }
    write_bytes(bad, bytes + "x");
    EXPECT_NE(error_of([&] { read_baked_sh(bad); }).find("trailing"), std::string::npos);
    std::string magic = bytes;
    magic[0] = 'X';
    write_bytes(bad, magic);
    EXPECT_NE(error_of([&] { read_baked_sh(bad); }).find("magic"), std::string::npos);
    std::string nan = bytes;
    nan[bytes.size() - 1] = char(0x7e);  // last half float: exponent all ones
    write_bytes(bad, nan);
    EXPECT_NE(error_of([&] { read_baked_sh(bad); }).find("not finite"), std::string::npos);
    EXPECT_EQ(error_of([&] { read_baked_sh(temp_file("missing.bsh")); }).rfind(temp_file("missing.bsh").string(), 0), 0u);

    // The frame field (version 2): kept through the round trip; unknown flags, versions and a
    // version-1 file (no frame field: world space) as the older builds wrote it. Version 4
    // (this build) puts the basis fields (16 bytes) after the frame and the saturation floor
    // (4 bytes) after mesh_crossings; version 1 files have neither: they are cut out here
    // (tests/methods/test_baked_basis.cpp has a v2 file, test_baked_saturate.cpp a v3 one).
    BakedSh framed = b;
    framed.frame = shader::FRAME_ALL;
    write_baked_sh(file, framed);
    EXPECT_EQ(read_baked_sh(file).frame, shader::FRAME_ALL);
    EXPECT_EQ(bytes.substr(8, 4), std::string("\x04\0\0\0", 4));  // the version
    // Without the frame and basis after the rays and the floor after mesh_crossings.
    std::string v1 = bytes.substr(0, 24) + bytes.substr(44, 8) + bytes.substr(56);
    v1[8] = 1;
    write_bytes(bad, v1);
    BakedSh old = read_baked_sh(bad);
    EXPECT_EQ(old.frame, 0u);
    EXPECT_EQ(old.coeffs, b.coeffs);
    EXPECT_EQ(old.rays, b.rays);
    EXPECT_EQ(old.geometry_hash, b.geometry_hash);
    std::string flags = bytes;
    flags[24] = 8;
    write_bytes(bad, flags);
    e = error_of([&] { read_baked_sh(bad); });
    EXPECT_EQ(e.rfind(bad.string(), 0), 0u) << e;
    EXPECT_NE(e.find("frame flags"), std::string::npos) << e;
    std::string v5 = bytes;
    v5[8] = 5;
    write_bytes(bad, v5);
    e = error_of([&] { read_baked_sh(bad); });
    EXPECT_EQ(e.rfind(bad.string(), 0), 0u) << e;
    EXPECT_NE(e.find("version 5"), std::string::npos) << e;

    // NaN or Inf in any float of the file: the header's miss_bias (offset 44), mesh_crossings
    // (48), saturate (52) and bake seconds (72, a double), and a half-float coefficient (Inf, NaN). Each is
    // an error naming the file. A NaN bake time was accepted and reached the render JSON.
    auto patched = [&](size_t at, const void* v, size_t n) {
        std::string b = bytes;
        std::memcpy(b.data() + at, v, n);
        return b;
    };
    const float f_nan = std::numeric_limits<float>::quiet_NaN(), f_inf = std::numeric_limits<float>::infinity();
    const double d_nan = std::numeric_limits<double>::quiet_NaN(), d_inf = std::numeric_limits<double>::infinity();
    float at44, at48, at52;
    double at72;
    std::memcpy(&at44, bytes.data() + 44, 4), std::memcpy(&at48, bytes.data() + 48, 4);
    std::memcpy(&at52, bytes.data() + 52, 4), std::memcpy(&at72, bytes.data() + 72, 8);
    ASSERT_EQ(at44, b.miss_bias);
    ASSERT_EQ(at48, b.mesh_crossings);
    ASSERT_EQ(at52, b.saturate);
    ASSERT_EQ(at72, b.bake_s);
    const uint16_t half_inf = 0x7c00, half_nan = 0xfe00;
    const struct {
        std::string bytes;
        const char* word;
    } non_finite[] = {
        {patched(44, &f_nan, 4), "non-finite miss_bias"},
        {patched(48, &f_inf, 4), "mesh_crossings"},
        {patched(52, &f_nan, 4), "saturate"},
        {patched(72, &d_nan, 8), "bake seconds"},
        {patched(72, &d_inf, 8), "bake seconds"},
        {patched(bytes.size() - 2, &half_inf, 2), "is not finite"},
        {patched(bytes.size() - 4, &half_nan, 2), "is not finite"},
    };
    for (const auto& c : non_finite) {
        SCOPED_TRACE(c.word);
        write_bytes(bad, c.bytes);
        const std::string e = error_of([&] { read_baked_sh(bad); });
        EXPECT_EQ(e.rfind(bad.string() + ":", 0), 0u) << e;
        EXPECT_NE(e.find(c.word), std::string::npos) << e;
    }

    // Against a different scene: vertex counts, then same counts but other geometry.
    Scene other = load_scene(kSmall, {"grooms[0].procedural.strands=65"});
    SceneAssets other_assets = load_assets(other);
    e = error_of([&] { check_baked_sh(r, other, other_assets, file.string()); });
    EXPECT_EQ(e.rfind(file.string(), 0), 0u) << e;
    EXPECT_NE(e.find("vertex count mismatch"), std::string::npos) << e;
    Scene moved = load_scene(kSmall, {"grooms[0].procedural.strands=64", "grooms[0].procedural.seed=2"});
    SceneAssets moved_assets = load_assets(moved);
    e = error_of([&] { check_baked_sh(r, moved, moved_assets, file.string()); });
    EXPECT_NE(e.find("different geometry"), std::string::npos) << e;
    // A different camera or resolution does not invalidate the bake.
    Scene camera = load_scene(kSmall, {"grooms[0].procedural.strands=64", "resolution=64,64"});
    EXPECT_NO_THROW(check_baked_sh(r, camera, load_assets(camera), file.string()));
}

// ---- renders on lavapipe ----

Image render(const Scene& scene, const SceneAssets& assets, VisibilityMethod& m, std::vector<uint32_t>* vis = nullptr) {
    gpu::Context ctx({"", true});
    RenderOptions opt;
    opt.warmup_frames = 0;
    opt.timed_frames = 1;
    Renderer r(ctx, scene, assets, m, opt);
    r.run_frame(0);
    Image img = r.read_image();
    if (vis) *vis = gpu::download<uint32_t>(ctx, r.resources().get("light_visibility"));
    EXPECT_EQ(ctx.validation_messages, 0);
    return img;
}

double sum(const Image& img) {
    double s = 0;
    for (float v : img.data) s += v;
    return s;
}

// Single scattering: the darker-than-unshadowed invariants hold for it (dual scattering can
// brighten shadowed hair, tests/stages/test_dual_scattering_gpu.cpp).
const std::vector<std::string> kRenderOverrides = {"resolution=128,128", "grooms[0].procedural.strands=512",
                                                   "grooms[0].material.dual_scattering=false"};

TEST(BakedShRender, GpuEvaluatesTheClampedShOfTheFile) {
    // A file with random coefficients in [-10, 10] (many reconstructions negative): the
    // pass must write t^max(n, 0) in each shadowed light's direction.
    Scene scene = load_scene(kSmall, kRenderOverrides);
    SceneAssets assets = load_assets(scene);
    BakedSh b = sample_data(scene, assets, 3);
    auto file = temp_file("gpu.bsh");
    write_baked_sh(file, b);
    BakedShMethod m;
    m.configure({{"file", file.string()}});
    std::vector<uint32_t> vis;
    render(scene, assets, m, &vis);
    const auto lights = frame_lights(scene, 0.f);
    const uint32_t stride = (uint32_t(lights.size()) + 3) / 4;
    const float t = fibre_transmittance(scene.grooms[0].material);
    const glm::vec3* pos = assets.grooms[0].positions.data();
    int clamped = 0;
    for (uint64_t v = 0; v < b.vertex_count(); v += 7) {
        float c[9];
        for (int k = 0; k < 9; ++k) c[k] = glm::unpackHalf1x16(b.coeffs[v * 9 + k]);
        for (uint32_t l = 0; l < lights.size(); ++l) {
            if (lights[l].radiance_shadows.w == 0.f) continue;
            glm::vec3 wi = uint32_t(lights[l].direction_type.w) % 256 == shader::LIGHT_DIRECTIONAL
                               ? -glm::vec3(lights[l].direction_type)
                               : glm::normalize(glm::vec3(lights[l].position_cos) - pos[v]);
            float n = sh_eval_clamped(3, c, wi);
            clamped += n == 0.f;
            float expect = transmittance_from_crossings(n, t);
            float got = float((vis[v * stride + l / 4] >> (8 * (l % 4))) & 255u) / 255.f;
            ASSERT_NEAR(got, expect, 1.5f / 255.f) << "vertex " << v << " light " << l;
        }
    }
    EXPECT_GT(clamped, 100);
}

TEST(BakedShRender, SmallSceneIsFiniteAndDarkerThanUnshadowed) {
    install_offline_side();
    Scene scene = load_scene(kSmall, kRenderOverrides);
    SceneAssets assets = load_assets(scene);
    auto unshadowed = create_method("unshadowed");
    Image ref = render(scene, assets, *unshadowed);
    auto m = create_method("baked-sh");
    m->configure({{"rays", 16}});
    Image img = render(scene, assets, *m);
    ASSERT_EQ(img.data.size(), ref.data.size());
    int darker = 0;  // values at least 5% darker: shadowed hair (a small part of the frame)
    for (size_t i = 0; i < img.data.size(); ++i) {
        ASSERT_TRUE(std::isfinite(img.data[i]));
        EXPECT_LE(img.data[i], ref.data[i] + 1e-4f) << i;
        darker += img.data[i] < 0.95f * ref.data[i];
    }
    EXPECT_GT(darker, 60);  // 93 at the default bias (6; 176 at 4), 128x128, 512 strands
    EXPECT_GT(m->report()["memory_bytes"].get<uint64_t>(), 0u);
}

TEST(BakedShRender, MissBiasBrightensMonotonically) {
    install_offline_side();
    Scene scene = load_scene(kSmall, kRenderOverrides);
    SceneAssets assets = load_assets(scene);
    double last = 0;
    for (double bias : {0.0, 2.0, 8.0}) {
        auto m = create_method("baked-sh");
        m->configure({{"rays", 16}, {"miss_bias", bias}});
        double s = sum(render(scene, assets, *m));
        if (bias > 0) EXPECT_GT(s, last) << bias;
        last = s;
    }
}

TEST(BakedShRender, RuntimeWithoutBakerAsksForABakedFile) {
    Scene scene = load_scene(kSmall, kRenderOverrides);
    SceneAssets assets = load_assets(scene);
    install_offline_side();
    ScopedOfflineServices runtime_only({});  // as in strandlab-rt: no in-process baker
    auto m = create_method("baked-sh");
    std::string e = error_of([&] { render(scene, assets, *m); });
    EXPECT_NE(e.find("strandlab bake"), std::string::npos) << e;
}

}  // namespace
}  // namespace strandlab
