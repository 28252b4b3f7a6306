// volume-raymarch and the shared density volume on lavapipe (validation on): the density
// is normalised to fibre projected area per volume, optical depth counts fibre crossings,
// the march writes bounded visibility that darkens the image, converges with steps, and
// bad parameters give clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "methods/density_volume.h"
#include "methods/environment_far.h"
#include "methods/offline_services.h"
#include "methods/volume_raymarch.h"
#include "pipeline/core/error.h"
#include "pipeline/core/frame_lights.h"
#include "pipeline/core/hair_material.h"
#include "pipeline/io/offline/vdb_io.h"
#include "pipeline/renderer.h"

using namespace strandlab;

namespace {

std::string scene_path(const std::string& name) { return std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/" + name; }

gpu::Context& context() {
    static gpu::Context ctx({"", true});
    return ctx;
}

// One frame of a scene with a method; buffers stay readable until destruction.
struct MethodRun {
    std::unique_ptr<VisibilityMethod> method;
    std::unique_ptr<Renderer> renderer;
    MethodRun(const Scene& scene, const SceneAssets& assets, const std::string& name, const nlohmann::json& params = {}) {
        method = create_method(name);
        method->configure(params.is_null() ? nlohmann::json::object() : params);
        renderer = std::make_unique<Renderer>(context(), scene, assets, *method, RenderOptions{});
        renderer->run_frame(0);
    }
    ~MethodRun() { EXPECT_EQ(context().validation_messages, 0) << "Vulkan validation messages were reported"; }
    template <typename T>
    std::vector<T> get(const std::string& buffer) { return gpu::download<T>(context(), renderer->resources().get(buffer)); }
    const DensityVolume& volume() const { return static_cast<VolumeRaymarchMethod&>(*method).volume(); }
};

float visibility(const std::vector<uint32_t>& vis, uint32_t stride, uint32_t v, uint32_t l) {
    return float((vis[size_t(v) * stride + l / 4] >> (8 * (l % 4))) & 255u) / 255.f;
}

// CPU twin of density_sample.glsl (trilinear between voxel centres, zero outside).
float sample(const VoxelGrid& g, glm::vec3 p) {
    glm::vec3 u = (p - g.origin) / g.voxel_size - 0.5f, b = glm::floor(u), f = u - b;
    float s = 0;
    for (int k = 0; k < 8; ++k) {
        glm::ivec3 c = glm::ivec3(b) + glm::ivec3(k & 1, (k >> 1) & 1, k >> 2);
        if (glm::any(glm::lessThan(c, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(c, glm::ivec3(g.dims))))
            continue;
        glm::vec3 w = glm::mix(1.f - f, f, glm::vec3(k & 1, (k >> 1) & 1, k >> 2));
        s += w.x * w.y * w.z * g.values[c.x + size_t(g.dims.x) * (c.y + size_t(g.dims.y) * c.z)];
    }
    return s;
}

// Optical depth along a whole line through the grid (midpoint rule, fine steps).
float optical_depth(const VoxelGrid& g, glm::vec3 from, glm::vec3 to, int steps = 4096) {
    glm::vec3 d = to - from;
    float dt = glm::length(d) / steps, tau = 0;
    for (int i = 0; i < steps; ++i) tau += sample(g, from + d * ((i + 0.5f) / steps)) * dt;
    return tau;
}

// A scene of hand-made strands: small.json's material and head, with `lights`.
struct Custom {
    Scene scene;
    SceneAssets assets;
    explicit Custom(std::vector<Light> lights = {}) {
        scene = load_scene(scene_path("small.json"), {"resolution=64,64"});
        assets = load_assets(scene);
        assets.grooms[0] = Groom{};
        assets.grooms[0].name = "hair";
        if (!lights.empty()) scene.lights = lights;
    }
    void strand(glm::vec3 a, glm::vec3 b, int segments, float radius) {
        Groom& g = assets.grooms[0];
        std::vector<glm::vec3> pts;
        for (int i = 0; i <= segments; ++i) pts.push_back(glm::mix(a, b, float(i) / segments));
        g.add_strand(pts);
        g.thickness.resize(g.positions.size(), radius);
    }
};

Light directional(glm::vec3 dir, bool shadows = true) {
    Light l;
    l.type = LightType::Directional;
    l.direction = Animated<glm::vec3>(dir);
    l.shadows = shadows;
    return l;
}

Light point(glm::vec3 pos) {
    Light l;
    l.type = LightType::Point;
    l.position = Animated<glm::vec3>(pos);
    return l;
}

}  // namespace

TEST(DensityVolume, LayoutGivesTheLongestAxisTheResolutionAndCubicVoxels) {
    Bounds b;
    b.add(glm::vec3(0, 0, 0));
    b.add(glm::vec3(0.2f, 0.1f, 0.05f));
    auto g = density_grid_layout(b, 64, 7);
    EXPECT_EQ(g.dims_offset.x, 64u);
    EXPECT_EQ(g.dims_offset.w, 7u);
    float v = g.origin_voxel.w;
    EXPECT_NEAR(v, 0.2f / 62.f, 1e-7f);
    // Every axis covers the bounds with at least one voxel of padding on each side.
    for (int a = 0; a < 3; ++a) {
        EXPECT_LE(g.origin_voxel[a], b.lo[a] - 0.999f * v);
        EXPECT_GE(g.origin_voxel[a] + g.dims_offset[a] * v, b.hi[a] + 0.999f * v);
        EXPECT_LE(g.dims_offset[a] * v, b.extent()[a] + 3.f * v);
    }
    EXPECT_THROW(density_grid_layout(b, 257, 0), Error);
    EXPECT_THROW(density_grid_layout(b, 1, 0), Error);
}

TEST(DensityVolume, IntegralEqualsTotalProjectedFibreArea) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=64,64"});
    SceneAssets assets = load_assets(scene);
    MethodRun run(scene, assets, "volume-raymarch", {{"grid_resolution", 96}, {"steps", 4}});
    auto grids = run.volume().download(context(), run.renderer->resources());
    ASSERT_EQ(grids.size(), 1u);
    const VoxelGrid& g = grids[0];
    EXPECT_EQ(std::max({g.dims.x, g.dims.y, g.dims.z}), 96u);
    double sum = 0;
    for (float v : g.values) {
        ASSERT_TRUE(std::isfinite(v) && v >= 0.f);
        sum += double(v) * g.voxel_size * g.voxel_size * g.voxel_size;
    }
    const Groom& gr = assets.grooms[0];
    double area = 0;
    float r = scene.grooms[0].material.radius;
    for (size_t s = 0; s < gr.strand_count(); ++s)
        for (uint32_t v = gr.strand_offsets[s]; v + 1 < gr.strand_offsets[s + 1]; ++v)
            area += 2.0 * r * glm::length(gr.positions[v + 1] - gr.positions[v]);
    EXPECT_NEAR(sum / area, 1.0, 0.02) << "volume integral " << sum << " vs projected area " << area;
}

TEST(DensityVolume, UnderLodEachDrawnStrandStandsForTheStrandsItReplaces) {
    // A quarter of the strands drawn: the volume still integrates to the whole groom's
    // projected fibre area (strands are shuffled, so the prefix is a fair sample), not a
    // quarter of it, and to exactly 4x the drawn prefix's.
    Scene scene = load_scene(scene_path("small.json"),
                             {"resolution=64,64", "effects=[\"lod\"]", "lod={\"min_strands\":10,\"tile_budget\":1e9}"});
    const uint32_t kept = uint32_t(load_assets(scene).grooms[0].strand_count() / 4);
    scene = load_scene(scene_path("small.json"),
                       {"resolution=64,64", "effects=[\"lod\"]",
                        "lod={\"min_strands\":10,\"tile_budget\":1e9,\"max_strands\":" + std::to_string(kept) + "}"});
    SceneAssets assets = load_assets(scene);
    MethodRun run(scene, assets, "volume-raymarch", {{"grid_resolution", 96}, {"steps", 4}});
    ASSERT_EQ(run.renderer->models()[0].vertices.y, assets.grooms[0].strand_offsets[kept]);
    auto grids = run.volume().download(context(), run.renderer->resources());
    const VoxelGrid& g = grids[0];
    double sum = 0;
    for (float v : g.values) sum += double(v) * g.voxel_size * g.voxel_size * g.voxel_size;
    const Groom& gr = assets.grooms[0];
    const float r = scene.grooms[0].material.radius;
    double all = 0, drawn = 0;
    for (size_t s = 0; s < gr.strand_count(); ++s)
        for (uint32_t v = gr.strand_offsets[s]; v + 1 < gr.strand_offsets[s + 1]; ++v) {
            const double a = 2.0 * r * glm::length(gr.positions[v + 1] - gr.positions[v]);
            all += a;
            if (s < kept) drawn += a;
        }
    const double stands_for = double(gr.strand_count()) / kept;
    EXPECT_NEAR(sum / (stands_for * drawn), 1.0, 0.02);
    EXPECT_NEAR(sum / all, 1.0, 0.05);
}

TEST(DensityVolume, OneStrandGivesAboutOneCrossingAndDensityScalesLinearly) {
    // A fibre one voxel wide along x: a perpendicular ray through its axis crosses it once.
    const int res = 34;
    const float len = 0.2f, voxel = len / (res - 2), radius = 0.6f * voxel;
    glm::vec3 a(-0.1f, 1.5f, 0.3f), b(0.1f, 1.5f, 0.3f);
    float tau1 = 0;
    for (int copies : {1, 3}) {
        Custom c;
        for (int i = 0; i < copies; ++i) c.strand(a, b, 20, radius);
        MethodRun run(c.scene, c.assets, "volume-raymarch", {{"grid_resolution", res}, {"steps", 4}});
        auto g = run.volume().download(context(), run.renderer->resources())[0];
        EXPECT_EQ(g.dims.x, uint32_t(res));
        glm::vec3 mid = 0.5f * (a + b);
        float tau = optical_depth(g, mid - glm::vec3(0, 0.05f, 0), mid + glm::vec3(0, 0.05f, 0));
        float tau_z = optical_depth(g, mid - glm::vec3(0, 0, 0.05f), mid + glm::vec3(0, 0, 0.05f));
        if (copies == 1) {
            tau1 = tau;
            EXPECT_GT(tau, 0.5f);
            EXPECT_LT(tau, 2.0f);
            EXPECT_GT(tau_z, 0.5f);
            EXPECT_LT(tau_z, 2.0f);
            // A parallel ray beside the fibre (3 voxels off) sees nothing.
            EXPECT_LT(optical_depth(g, mid + glm::vec3(0, -0.05f, 3 * voxel), mid + glm::vec3(0, 0.05f, 3 * voxel)),
                      1e-4f);
        } else {
            EXPECT_NEAR(tau / tau1, 3.0, 0.01);
        }
    }
}

namespace {
// Horizontal layers of parallel fibres over a thin probe strand, lit from straight above.
struct Slab : Custom {
    static constexpr float spacing = 1e-3f, radius = 1e-4f;  // 2r/s = 0.2 crossings per layer
    uint32_t probe_first = 0, probe_count = 0;
    Slab(int layers, std::vector<Light> lights) : Custom(std::move(lights)) {
        for (int j = 0; j < layers; ++j)
            for (int k = 0; k <= 100; ++k) {
                float z = -0.05f + k * spacing, y = 1.6f - j * 0.004f;
                strand({-0.05f, y, z}, {0.05f, y, z}, 10, radius);
            }
        probe_first = uint32_t(assets.grooms[0].positions.size());
        strand({-0.02f, 1.55f, 0.0005f}, {0.02f, 1.55f, 0.0005f}, 8, 1e-7f);
        probe_count = 9;
    }
    double expected(int layers) const { return layers * 2.0 * radius / spacing; }
};
}  // namespace

TEST(VolumeRaymarch, OpticalDepthThroughASlabCountsItsFibres) {
    double tau[2];
    for (int i = 0; i < 2; ++i) {
        int layers = 4 * (i + 1);
        Slab s(layers, {directional({0, -1, 0}), directional({0, -1, 0}, false), point({0, 1.56f, 0}),
                        point({0, 1.7f, 0})});
        float t = fibre_transmittance(s.scene.grooms[0].material);
        ASSERT_GT(t, 0.05f);
        ASSERT_LT(t, 0.95f);
        MethodRun run(s.scene, s.assets, "volume-raymarch", {{"grid_resolution", 64}, {"steps", 64}});
        auto vis = run.get<uint32_t>("light_visibility");
        uint32_t stride = run.renderer->setup().visibility_stride;
        ASSERT_EQ(stride, 1u);
        double mean_tau = 0;
        for (uint32_t v = s.probe_first; v < s.probe_first + s.probe_count; ++v) {
            float above = visibility(vis, stride, v, 0);
            EXPECT_EQ(visibility(vis, stride, v, 1), 1.f) << "a light without shadows is fully visible";
            // A point light between the probe and the slab: the march ends at the light.
            EXPECT_GT(visibility(vis, stride, v, 2), 0.98f);
            // A point light above the slab sees (nearly) the same fibres as the directional one.
            EXPECT_NEAR(visibility(vis, stride, v, 3), above, 0.03f);
            mean_tau += std::log(above) / std::log(t) / s.probe_count;
        }
        EXPECT_NEAR(mean_tau, s.expected(layers), 0.12 * s.expected(layers)) << layers << " layers";
        tau[i] = mean_tau;
    }
    EXPECT_NEAR(tau[1] / tau[0], 2.0, 0.15) << "twice the layers, twice the optical depth";
}

TEST(VolumeRaymarch, SmallSceneIsBoundedAndDarkerThanUnshadowed) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=128,128", "grooms[0].material.dual_scattering=false"});  // single scattering: never brighter than unshadowed
    SceneAssets assets = load_assets(scene);
    Image lit, shadowed;
    std::vector<glm::vec3> shaded_lit, shaded;
    {
        MethodRun run(scene, assets, "unshadowed");
        lit = run.renderer->read_image();
        shaded_lit = run.renderer->read_shaded();
    }
    MethodRun run(scene, assets, "volume-raymarch");
    shadowed = run.renderer->read_image();
    shaded = run.renderer->read_shaded();
    auto vis = run.get<uint32_t>("light_visibility");
    auto lights = frame_lights(scene, 0);
    uint32_t stride = run.renderer->setup().visibility_stride, nv = uint32_t(assets.grooms[0].vertex_count());
    ASSERT_GE(vis.size(), size_t(nv) * stride);
    double mean = 0;
    int shadowed_lights = 0;
    for (uint32_t l = 0; l < lights.size(); ++l) {
        bool casts = lights[l].radiance_shadows.w > 0.5f;
        shadowed_lights += casts;
        for (uint32_t v = 0; v < nv; ++v) {
            float x = visibility(vis, stride, v, l);
            if (!casts) ASSERT_EQ(x, 1.f) << "light " << l << " casts no shadows";
            else mean += x;
        }
    }
    mean /= double(nv) * shadowed_lights;
    EXPECT_LT(mean, 0.97) << "some light is blocked inside the groom";
    EXPECT_GT(mean, 0.2) << "not black everywhere";
    double sum_lit = 0, sum_shadowed = 0;
    for (uint32_t v = 0; v < nv; ++v)
        for (int c = 0; c < 3; ++c) {
            ASSERT_TRUE(std::isfinite(shaded[v][c]));
            ASSERT_LE(shaded[v][c], shaded_lit[v][c] * 1.0001f + 1e-7f) << "vertex " << v;
            sum_lit += shaded_lit[v][c];
            sum_shadowed += shaded[v][c];
        }
    EXPECT_LT(sum_shadowed, 0.97 * sum_lit);
    int darker = 0;
    for (size_t i = 0; i < lit.data.size(); ++i) {
        ASSERT_TRUE(std::isfinite(shadowed.data[i]));
        ASSERT_LE(shadowed.data[i], lit.data[i] + 1e-5f) << "value " << i;
        darker += shadowed.data[i] < lit.data[i] - 1e-3f;
    }
    EXPECT_GT(darker, 300) << "hair pixels are darker";
}

TEST(VolumeRaymarch, MoreStepsConverge) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=64,64", "grooms[0].procedural.strands=256"});
    SceneAssets assets = load_assets(scene);
    std::map<int, std::vector<uint32_t>> vis;
    for (int steps : {8, 16, 64, 128}) {
        MethodRun run(scene, assets, "volume-raymarch", {{"steps", steps}});
        vis[steps] = run.get<uint32_t>("light_visibility");
    }
    auto diff = [&](int a, int b) {
        double d = 0;
        for (size_t i = 0; i < vis[a].size(); ++i)
            for (int k = 0; k < 4; ++k)
                d += std::abs(int((vis[a][i] >> (8 * k)) & 255u) - int((vis[b][i] >> (8 * k)) & 255u));
        return d / vis[a].size();
    };
    double coarse = diff(8, 16), fine = diff(64, 128);
    EXPECT_GT(coarse, 0.0);
    EXPECT_LT(fine, 0.5 * coarse) << "8 vs 16 steps: " << coarse << ", 64 vs 128: " << fine;
}

// Steps growing away from the vertex are weighted by their lengths: through a slab far from
// the probes (where growing steps are longest) they count the same fibres as even steps.
TEST(VolumeRaymarch, GrowingStepsCountTheSameFibres) {
    const int layers = 8;
    Slab s(layers, {directional({0, -1, 0})});
    const double t = fibre_transmittance(s.scene.grooms[0].material);
    double tau[2];
    for (int g = 0; g < 2; ++g) {
        MethodRun run(s.scene, s.assets, "volume-raymarch", {{"grid_resolution", 64}, {"steps", 64}, {"step_growth", double(g)}});
        auto vis = run.get<uint32_t>("light_visibility");
        tau[g] = 0;
        for (uint32_t v = s.probe_first; v < s.probe_first + s.probe_count; ++v)
            tau[g] += std::log(visibility(vis, 1, v, 0)) / std::log(t) / s.probe_count;
        EXPECT_NEAR(tau[g], s.expected(layers), 0.12 * s.expected(layers)) << "step_growth " << g;
    }
    EXPECT_NEAR(tau[1], tau[0], 0.05 * tau[0]);
}

// Inside hair the densest stretch of a shadow ray is next to its vertex: with 8 samples
// towards the environment's directions, steps growing away from it come closer to a
// 256-sample march than even steps do (the default rests on this, measured on the training
// scenes against exact visibility: results/training/step-growth/).
TEST(VolumeRaymarch, GrowingStepsConvergeFasterInsideTheHair) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=64,64", "grooms[0].procedural.strands=256"});
    SceneAssets assets = load_assets(scene);
    scene.lights.assign(1, Light{});
    scene.lights[0].type = LightType::Environment;
    auto bytes = [&](int steps, double growth) {
        MethodRun run(scene, assets, "volume-raymarch",
                      {{"environment_steps", steps}, {"environment_step_growth", growth}, {"environment_cone", 0.0}});
        auto vis = run.get<uint32_t>("light_visibility");
        std::vector<int> b;
        for (uint32_t x : vis)
            for (int k = 0; k < 4; ++k) b.push_back(int((x >> (8 * k)) & 255u));
        return b;
    };
    const std::vector<int> fine = bytes(256, 0.0), even = bytes(8, 0.0), grown = bytes(8, 1.0);
    double err_even = 0, err_grown = 0;
    for (size_t i = 0; i < fine.size(); ++i) {
        err_even += std::abs(even[i] - fine[i]);
        err_grown += std::abs(grown[i] - fine[i]);
    }
    std::printf("[ measured ] mean byte error of 8 samples vs 256: even %.2f, growing %.2f\n", err_even / fine.size(),
                err_grown / fine.size());
    EXPECT_LT(err_grown, 0.8 * err_even);
}

TEST(VolumeRaymarch, StartOffsetReducesSelfOcclusion) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=64,64", "grooms[0].procedural.strands=256"});
    SceneAssets assets = load_assets(scene);
    double mean[2];
    int i = 0;
    for (double offset : {0.0, 2.0}) {
        MethodRun run(scene, assets, "volume-raymarch", {{"start_offset", offset}});
        auto vis = run.get<uint32_t>("light_visibility");
        double s = 0;
        for (uint32_t x : vis) s += (x & 255u) / 255.0;  // light 0: the shadowed directional light
        mean[i++] = s / vis.size();
    }
    EXPECT_GT(mean[1], mean[0] + 1e-3);
}

// The declared default fixes a parameter's type: a float parameter given an integer once
// still takes a fraction later (an experiment sweep reconfigures one method object), and an
// integer parameter still refuses a fraction.
TEST(VolumeRaymarch, ParameterTypesComeFromTheDeclaredDefault) {
    auto m = create_method("volume-raymarch");
    m->configure({{"start_offset", 0}});
    EXPECT_TRUE(m->params()["start_offset"].is_number_float());
    EXPECT_NO_THROW(m->configure({{"start_offset", 0.25}}));
    EXPECT_DOUBLE_EQ(m->params()["start_offset"].get<double>(), 0.25);
    EXPECT_THROW(m->configure({{"steps", 2.5}}), Error);
}

TEST(VolumeRaymarch, BadParametersGiveClearErrors) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=32,32", "grooms[0].procedural.strands=64"});
    SceneAssets assets = load_assets(scene);
    auto expect_error = [&](const nlohmann::json& params, const std::string& words) {
        auto m = create_method("volume-raymarch");
        try {
            m->configure(params);  // the table refuses most
            Renderer r(context(), scene, assets, *m, {});
            FAIL() << "expected an error for " << params.dump();
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        }
    };
    expect_error({{"grid_resolution", 257}}, "parameter 'grid_resolution' must be an integer 2..256 (got 257)");
    expect_error({{"steps", 0}}, "parameter 'steps' must be an integer 1..1024 (got 0)");
    expect_error({{"start_offset", -1.0}}, "start_offset");
    // Without the offline side (strandlab-rt) there is no VDB writer.
    {
        ScopedOfflineServices runtime_only({});
        expect_error({{"dump_vdb", "/tmp/x.vdb"}}, "VDB output needs the full strandlab binary");
    }
    auto m = create_method("volume-raymarch");
    EXPECT_THROW(m->configure({{"grid_resolution", "high"}}), Error);
    auto report = m->report().dump();
    EXPECT_NE(report.find("head mesh does not enter the volume"), std::string::npos);
}

TEST(VolumeRaymarch, DumpVdbWritesTheFramesDensity) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=32,32", "grooms[0].procedural.strands=256"});
    SceneAssets assets = load_assets(scene);
    auto file = std::filesystem::temp_directory_path() / "strandlab_test_density.vdb";
    std::filesystem::remove(file);
    OfflineServices with_vdb;
    with_vdb.vdb_writer = write_vdb;
    ScopedOfflineServices services(with_vdb);
    MethodRun run(scene, assets, "volume-raymarch", {{"grid_resolution", 40}, {"dump_vdb", file.string()}});
    auto expected = run.volume().download(context(), run.renderer->resources());
    auto report = run.method->report();
    EXPECT_EQ(report["vdb_file"], file.string());
    auto back = read_vdb(file);
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].name, "density");
    EXPECT_EQ(back[0].dims, expected[0].dims);
    EXPECT_NEAR(back[0].voxel_size, expected[0].voxel_size, 1e-7f);
    EXPECT_NEAR(glm::length(back[0].origin - expected[0].origin), 0.f, 1e-6f);
    EXPECT_EQ(back[0].values, expected[0].values);
    std::filesystem::remove(file);
}

namespace {
// Per light byte differences of two light_visibility buffers: the largest and the mean.
std::pair<int, double> byte_difference(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
    EXPECT_EQ(a.size(), b.size());
    int worst = 0;
    double sum = 0;
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        for (int k = 0; k < 4; ++k) {
            int d = std::abs(int((a[i] >> (8 * k)) & 255u) - int((b[i] >> (8 * k)) & 255u));
            worst = std::max(worst, d);
            sum += d;
        }
    return {worst, sum / (4.0 * std::max<size_t>(a.size(), 1))};
}
}  // namespace

// Issue 9 item 5: the density in a 3D image, filtered by the texture unit. Two grooms, so
// the second grid's place in the atlas (after a slice of zeros) is exercised too: a wrong
// origin or a filter blending the grids would move whole shadows, not a few bytes.
TEST(VolumeRaymarch, DensityImageMatchesTheBufferWithinTheFiltersPrecision) {
    Scene scene = load_scene(scene_path("small-overflow.json"), {"resolution=64,64"});
    SceneAssets assets = load_assets(scene);
    ASSERT_EQ(assets.grooms.size(), 2u);
    std::vector<uint32_t> vis[2];
    for (int image = 0; image < 2; ++image) {
        MethodRun run(scene, assets, "volume-raymarch", {{"grid_resolution", 48}, {"density_image", image == 1}, {"environment_cone", 0.0},
                                                              {"environment_near", 0.0}});  // the buffer has no far field
        vis[image] = run.get<uint32_t>("light_visibility");
        auto report = run.method->report();
        EXPECT_EQ(report["memory_bytes"].contains("density_atlas"), image == 1);
        if (image) {
            // Stacked along z: both grids' depths plus the zero slice between them.
            const auto& g = run.volume().grids();
            EXPECT_EQ(g[1].atlas_origin.z, g[0].dims_offset.z + 1);
            EXPECT_EQ(report["density_atlas"][2].get<uint32_t>(), g[0].dims_offset.z + 1 + g[1].dims_offset.z);
        }
    }
    auto [worst, mean] = byte_difference(vis[0], vis[1]);
    // Hardware trilinear weights have 8 fractional bits on most GPUs (lavapipe: exact).
    EXPECT_LE(worst, 4) << "largest byte difference";
    EXPECT_LT(mean, 0.25) << "mean byte difference";
    double lit = 0;
    for (uint32_t x : vis[0]) lit += (x & 255u) / 255.0;
    EXPECT_LT(lit / vis[0].size(), 0.97) << "the scene has shadows to compare";
}

// density_half: the image in 16-bit floats (11 significant bits) gives the float image's
// bytes within one, at half the image's bytes; probes take the same image.
TEST(VolumeRaymarch, HalfDensityImageMatchesTheFloatImage) {
    Scene scene = load_scene(scene_path("small-overflow.json"), {"resolution=64,64"});
    SceneAssets assets = load_assets(scene);
    std::vector<uint32_t> vis[2];
    uint64_t bytes[2];
    for (int half = 0; half < 2; ++half) {
        MethodRun run(scene, assets, "volume-raymarch", {{"grid_resolution", 48}, {"density_half", half == 1}, {"environment_cone", 0.0}});
        vis[half] = run.get<uint32_t>("light_visibility");
        auto report = run.method->report();
        bytes[half] = report["memory_bytes"]["density_atlas"].get<uint64_t>();
        EXPECT_EQ(report["density_read"].get<std::string>().find("16-bit") != std::string::npos, half == 1);
    }
    EXPECT_EQ(bytes[1] * 2, bytes[0]);
    auto [worst, mean] = byte_difference(vis[0], vis[1]);
    EXPECT_LE(worst, 1) << "largest byte difference";
    EXPECT_LT(mean, 0.05) << "mean byte difference";
    size_t shadowed = 0;
    for (uint32_t x : vis[0]) shadowed += (x & 255u) < 200u;
    EXPECT_GT(shadowed, vis[0].size() / 10) << "the scene has shadows to compare";
    MethodRun probes(scene, assets, "probes", {{"grid_resolution", 48}, {"density_half", true}, {"cone", 0.0}});
    EXPECT_EQ(probes.method->report()["memory_bytes"]["density_atlas"].get<uint64_t>(), bytes[1]);
}

// Early stop only skips samples once the result already rounds to 0 in 8 bits: the bytes
// are the same with and without it, on a slab thick enough that many marches end early.
TEST(VolumeRaymarch, EarlyStopLeavesEveryByteAsItWas) {
    Slab s(80, {directional({0, -1, 0}), directional({0.3f, -1, 0.2f})});
    std::vector<uint32_t> vis[2];
    for (int stop = 0; stop < 2; ++stop) {
        MethodRun run(s.scene, s.assets, "volume-raymarch", {{"grid_resolution", 64}, {"early_stop", stop == 1}});
        vis[stop] = run.get<uint32_t>("light_visibility");
    }
    EXPECT_EQ(vis[0], vis[1]);
    size_t black = 0;
    for (uint32_t x : vis[1]) black += (x & 255u) == 0u;
    EXPECT_GT(black, vis[1].size() / 5) << "the slab must stop many marches";
}

// environment_steps marches only the environment's directions with fewer samples: a
// directional light along one of them keeps `steps` (it does not take that direction's
// result, which share_directions would otherwise hand it), and the environment's bytes move.
TEST(VolumeRaymarch, EnvironmentStepsAndGrowthChangeOnlyTheEnvironmentsDirections) {
    Light env;
    env.type = LightType::Environment;
    const glm::vec3 up = environment_directions()[0];  // its rays climb through the slab's layers
    Slab s(20, {env, directional(-up)});
    const uint32_t key = shader::ENV_DIRECTIONS;  // the directional light follows the 8 directions
    // 0: as the key light; 1: 2 samples; 2: growing steps.
    const nlohmann::json params[3] = {
        {{"grid_resolution", 64}, {"environment_steps", 0}, {"environment_step_growth", 0.0}, {"environment_cone", 0.0},
         {"environment_near", 0.0}},
        {{"grid_resolution", 64}, {"environment_steps", 2}, {"environment_step_growth", 0.0}, {"environment_cone", 0.0},
         {"environment_near", 0.0}},
        {{"grid_resolution", 64}, {"environment_steps", 0}, {"environment_step_growth", 1.0}, {"environment_cone", 0.0},
         {"environment_near", 0.0}}};
    std::vector<uint32_t> vis[3];
    uint32_t stride = 0;
    for (int r = 0; r < 3; ++r) {
        MethodRun run(s.scene, s.assets, "volume-raymarch", params[r]);
        vis[r] = run.get<uint32_t>("light_visibility");
        stride = run.renderer->setup().visibility_stride;
    }
    const uint32_t nv = uint32_t(s.assets.grooms[0].vertex_count());
    int env_moved[3] = {0, 0, 0};
    for (uint32_t v = 0; v < nv; ++v) {
        // With as many steps the directional light shares direction 0's march: the same byte.
        ASSERT_EQ(visibility(vis[0], stride, v, key), visibility(vis[0], stride, v, 0)) << "vertex " << v;
        for (int r = 1; r < 3; ++r) {
            ASSERT_EQ(visibility(vis[r], stride, v, key), visibility(vis[0], stride, v, key)) << "run " << r << ", vertex " << v;
            env_moved[r] += visibility(vis[r], stride, v, 0) != visibility(vis[0], stride, v, 0);
        }
    }
    EXPECT_GT(env_moved[1], int(nv) / 10) << "2 samples instead of 32 must move the environment's bytes";
    EXPECT_GT(env_moved[2], int(nv) / 20) << "growing steps must move the environment's bytes";
}

// A cone (environment_cone) reads the density's mip levels, the means of the voxels across it:
// through a slab far wider than the cone it counts about the same fibres as the axis alone,
// moves the environment's bytes (it reads coarser levels), and leaves the key light's as they were.
TEST(VolumeRaymarch, EnvironmentConeCountsTheSlabsFibresAndLeavesTheKeyLight) {
    Light env;
    env.type = LightType::Environment;
    const glm::vec3 up = environment_directions()[0];
    Slab s(20, {env, directional(-up)});
    const uint32_t key = shader::ENV_DIRECTIONS;
    const float t = fibre_transmittance(s.scene.grooms[0].material);
    std::vector<uint32_t> vis[2];
    uint32_t stride = 0;
    for (int r = 0; r < 2; ++r) {
        MethodRun run(s.scene, s.assets, "volume-raymarch",
                      {{"grid_resolution", 64}, {"environment_steps", 32}, {"environment_cone", r ? 0.5 : 0.0},
                       {"environment_near", 0.0}});  // the cone marches whole rays
        vis[r] = run.get<uint32_t>("light_visibility");
        stride = run.renderer->setup().visibility_stride;
        const std::string read = run.method->report()["density_read"].get<std::string>();
        EXPECT_EQ(read.find("5 mip levels") != std::string::npos, r == 1) << read;
    }
    int moved = 0;
    double tau[2] = {0, 0};
    for (uint32_t v = s.probe_first; v < s.probe_first + s.probe_count; ++v) {
        ASSERT_EQ(visibility(vis[1], stride, v, key), visibility(vis[0], stride, v, key)) << "vertex " << v;
        moved += visibility(vis[1], stride, v, 0) != visibility(vis[0], stride, v, 0);
        for (int r = 0; r < 2; ++r) tau[r] += std::log(std::max(visibility(vis[r], stride, v, 0), 1.f / 255.f)) / std::log(t);
    }
    EXPECT_GT(moved, 0) << "the cone must read other levels than the axis";
    ASSERT_GT(tau[0], 0.5 * s.probe_count) << "the slab must shadow direction 0";
    EXPECT_NEAR(tau[1] / tau[0], 1.0, 0.15) << "a cone through a wide slab counts about the same fibres";
}

// The environment's far field (environment_near): an environment direction marches its first
// voxels and reads the rest, T from the ray's point there to the end of every grid, from coarse
// cells marched once. Through slab layers above a probe strand, alone in the groom's grid or in
// a grid of its own under another groom's slab (the cells then march the other grid), the far
// field counts about the fibres of the whole march and moves bytes (it is read); marching "near"
// past every grid is the whole march to the bit (the far part's fallback beyond the grid then
// finds nothing), and so is a groom with fewer listed vertices a cell than
// environment_far_vertices (its far field is not marched); the key light's bytes never move.
TEST(VolumeRaymarch, EnvironmentFarFieldCountsEveryGroomsFibres) {
    Light env;
    env.type = LightType::Environment;
    const glm::vec3 up = environment_directions()[0];  // its rays climb through the layers
    const uint32_t key = shader::ENV_DIRECTIONS;
    for (int grooms = 1; grooms <= 2; ++grooms) {
        Slab s(8, {env, directional(-up)});
        uint32_t probe_first = s.probe_first;
        if (grooms == 2) {  // the probe strand into a groom (and a grid) of its own
            Groom& slab = s.assets.grooms[0];
            Groom probe;
            probe.name = "probe";
            probe.add_strand(std::vector<glm::vec3>(slab.positions.begin() + s.probe_first, slab.positions.end()));
            probe.thickness.assign(probe.positions.size(), slab.thickness.back());
            slab.positions.resize(s.probe_first);
            slab.thickness.resize(s.probe_first);
            slab.strand_offsets.pop_back();
            probe_first = uint32_t(slab.positions.size());  // the second groom's vertices follow the first's
            s.assets.grooms.push_back(probe);  // (after which `slab` may dangle)
            GroomDesc d = s.scene.grooms[0];
            d.name = "probe";
            s.scene.grooms.push_back(d);
        }
        const float t = fibre_transmittance(s.scene.grooms[0].material);
        // 0: the whole march; 1: a quarter voxel near, the rest from the cells; 2: near past every
        // grid; 3: as 1 with a threshold of listed vertices a cell no groom reaches.
        const nlohmann::json base = {{"grid_resolution", 64}, {"environment_steps", 32}, {"environment_step_growth", 0.0},
                                     {"environment_near", 0.0}};
        nlohmann::json params[4] = {base, base, base, base};
        params[1].update({{"environment_near", 0.25}, {"environment_near_steps", 1}, {"environment_far_vertices", 0.0}});
        params[2].update({{"environment_near", 1000.0}, {"environment_near_steps", 32}, {"environment_far_vertices", 0.0}});
        params[3].update({{"environment_near", 0.25}, {"environment_near_steps", 1}, {"environment_far_vertices", 1e9}});
        std::vector<uint32_t> vis[4];
        uint32_t stride = 0;
        for (int r = 0; r < 4; ++r) {
            MethodRun run(s.scene, s.assets, "volume-raymarch", params[r]);
            ASSERT_EQ(run.renderer->setup().models.size(), size_t(grooms));
            vis[r] = run.get<uint32_t>("light_visibility");
            stride = run.renderer->setup().visibility_stride;
            const nlohmann::json rep = run.method->report();
            EXPECT_EQ(rep.contains("environment_far"), r > 0) << rep.dump();
            if (r > 0) EXPECT_GT(rep["memory_bytes"]["environment_far"].get<uint64_t>(), 0u);
        }
        EXPECT_EQ(vis[2], vis[0]) << grooms << " grooms: near past every grid is the whole march";
        EXPECT_EQ(vis[3], vis[0]) << grooms << " grooms: below the threshold a groom marches the whole ray";
        EXPECT_NE(vis[1], vis[0]) << grooms << " grooms: the far field must be read";
        double tau[2] = {0, 0};
        for (uint32_t v = probe_first; v < probe_first + s.probe_count; ++v) {
            ASSERT_EQ(visibility(vis[1], stride, v, key), visibility(vis[0], stride, v, key)) << "vertex " << v;
            for (int r = 0; r < 2; ++r) tau[r] += std::log(std::max(visibility(vis[r], stride, v, 0), 1.f / 255.f)) / std::log(t);
        }
        ASSERT_GT(tau[0], 0.5 * s.probe_count) << "the slab must shadow direction 0";
        EXPECT_NEAR(tau[1] / tau[0], 1.0, 0.1) << grooms << " grooms: the far field counts the slab's fibres";
    }
}

// The far field's image: each grid's cells (its voxels over the cell size, rounded up) as two slabs
// of four directions, a slice of zeros between slabs and between grids; a stack past the device's
// 3D image limit is refused with a reason (the method then marches whole rays, with a warning).
TEST(VolumeRaymarch, EnvironmentFarLayoutStacksSlabsAndRefusesPastTheImageLimit) {
    auto grid = [](glm::uvec3 dims) {
        shader::DensityGridGpu g{};
        g.dims_offset = glm::uvec4(dims, 0);
        return g;
    };
    VkExtent3D e;
    const auto f = environment_far_layout({grid({10, 12, 7}), grid({5, 3, 9})}, 2, e);
    ASSERT_EQ(f.size(), 2u);
    EXPECT_EQ(f[0].cells_z, glm::uvec4(5, 6, 4, 0));
    EXPECT_EQ(f[1].cells_z, glm::uvec4(3, 2, 5, 2 * (4 + 1) - 1 + 1));  // grid 0's two slabs, then a zero slice
    EXPECT_EQ(e.width, 5u);
    EXPECT_EQ(e.height, 6u);
    EXPECT_EQ(e.depth, f[1].cells_z.w + 2 * (5 + 1) - 1);
    const uint32_t limit = context().props.limits.maxImageDimension3D;
    std::vector<shader::DensityGridGpu> many(limit / 256 + 1, grid({256, 256, 256}));
    EXPECT_NE(EnvironmentFar::unsupported(context(), many, 1).find("maxImageDimension3D"), std::string::npos);
    EXPECT_EQ(EnvironmentFar::unsupported(context(), {grid({256, 256, 256})}, 1), "");
}

namespace {
// Where the far field cannot serve (`params` say why), environment_near leaves it off: no pass, no
// image, no report, and the same bytes as the whole march.
void expect_no_far_field(const Slab& s, nlohmann::json params) {
    std::vector<uint32_t> vis[2];
    for (int r = 0; r < 2; ++r) {
        params["environment_near"] = r ? 2.0 : 0.0;
        params["environment_far_vertices"] = 0.0;
        MethodRun run(s.scene, s.assets, "volume-raymarch", params);
        vis[r] = run.get<uint32_t>("light_visibility");
        EXPECT_FALSE(run.method->report().contains("environment_far")) << params.dump();
        EXPECT_FALSE(run.renderer->resources().has("environment_far")) << params.dump();
    }
    EXPECT_EQ(vis[0], vis[1]) << params.dump();
}

Light environment(bool shadows = true) {
    Light env;
    env.type = LightType::Environment;
    env.shadows = shadows;
    return env;
}
}  // namespace

// Without the density image (the far field is marched from it) environment_near warns and
// marches whole rays.
TEST(VolumeRaymarch, EnvironmentFarFieldNeedsTheDensityImage) {
    expect_no_far_field(Slab(4, {environment()}), {{"grid_resolution", 32}, {"density_image", false}});
}

// Without a shadow-casting environment there is nothing for a far field to hold.
TEST(VolumeRaymarch, EnvironmentFarFieldOnlyWithAShadowingEnvironment) {
    expect_no_far_field(Slab(4, {directional({0, -1, 0})}), {{"grid_resolution", 32}});
    expect_no_far_field(Slab(4, {environment(false), directional({0, -1, 0})}), {{"grid_resolution", 32}});
}

// A cone reads the density's mip levels along the whole ray, which the far field (axes from cell
// centres) does not hold: with environment_cone the far field is off.
TEST(VolumeRaymarch, EnvironmentConeTurnsTheFarFieldOff) {
    expect_no_far_field(Slab(8, {environment()}), {{"grid_resolution", 64}, {"environment_cone", 0.5}});
}

// The cone models read the density's variance across a cone from the atlas's second channel:
// for one mean and variance the mean's exp is the darkest transmittance (Jensen) and the
// two-point distribution (gaps and clumps) the brightest a gamma lies between, so for every
// vertex and environment direction mean <= gamma <= two-point (up to the 8-bit rounding);
// the slab's edges spread the density, so gamma moves bytes; without a cone the model is
// ignored, to the bit.
TEST(VolumeRaymarch, ConeModelsOrderTheTransmittanceFromMeanToGammaToTwoPoint) {
    Light env;
    env.type = LightType::Environment;
    Slab s(20, {env});
    const char* models[] = {"mean", "gamma", "two-point"};
    std::vector<uint32_t> vis[3], axis[2];
    uint32_t stride = 0;
    for (int m = 0; m < 3; ++m) {
        MethodRun run(s.scene, s.assets, "volume-raymarch",
                      {{"grid_resolution", 64}, {"environment_steps", 8}, {"environment_cone", 0.5}, {"cone_model", models[m]},
                       {"environment_near", 0.0}});
        vis[m] = run.get<uint32_t>("light_visibility");
        stride = run.renderer->setup().visibility_stride;
        const std::string read = run.method->report()["density_read"].get<std::string>();
        EXPECT_EQ(read.find("its square") != std::string::npos, m > 0) << read;
        EXPECT_EQ(run.volume().atlas_texel_bytes(), m > 0 ? 4u : 2u) << "half floats, one or two channels";
    }
    for (int m = 0; m < 2; ++m) {
        MethodRun run(s.scene, s.assets, "volume-raymarch",
                      {{"grid_resolution", 64}, {"environment_steps", 8}, {"cone_model", models[m]}, {"environment_near", 0.0}});
        axis[m] = run.get<uint32_t>("light_visibility");
        EXPECT_EQ(run.volume().atlas_texel_bytes(), 2u) << "no cone: one channel";
    }
    EXPECT_EQ(axis[0], axis[1]) << "without a cone the model changes nothing";
    const uint32_t nv = uint32_t(s.assets.grooms[0].vertex_count());
    int moved = 0, shadowed = 0;
    const float slack = 1.5f / 255.f;
    for (uint32_t v = 0; v < nv; ++v)
        for (uint32_t d = 0; d < shader::ENV_DIRECTIONS; ++d) {
            const float mean = visibility(vis[0], stride, v, d), gamma = visibility(vis[1], stride, v, d),
                        two = visibility(vis[2], stride, v, d);
            ASSERT_LE(mean, gamma + slack) << "vertex " << v << " direction " << d;
            ASSERT_LE(gamma, two + slack) << "vertex " << v << " direction " << d;
            moved += gamma > mean + slack;
            shadowed += mean < 0.9f;
        }
    EXPECT_GT(shadowed, int(nv)) << "the slab must shadow the environment";
    EXPECT_GT(moved, 0) << "the variance across the slab's edges must brighten some cones";
}

// With a cone the atlas gets 5 mip levels: every side and each grid's z origin a multiple of
// the coarsest texel (16), grids a coarsest texel of zeros apart, so no level mixes two grooms.
TEST(DensityVolume, AtlasWithMipLevelsKeepsTwoGroomsApartAtEveryLevel) {
    Scene scene = load_scene(scene_path("small-overflow.json"), {"resolution=32,32"});
    SceneAssets assets = load_assets(scene);
    ASSERT_EQ(assets.grooms.size(), 2u);
    MethodRun run(scene, assets, "volume-raymarch", {{"grid_resolution", 40}, {"environment_cone", 0.5}});
    const DensityVolume& vol = run.volume();
    ASSERT_EQ(vol.atlas_mip_levels(), 5u);
    const VkExtent3D e = vol.atlas_extent();
    EXPECT_EQ(e.width % 16, 0u);
    EXPECT_EQ(e.height % 16, 0u);
    EXPECT_EQ(e.depth % 16, 0u);
    const auto& g = vol.grids();
    ASSERT_EQ(g.size(), 2u);
    EXPECT_EQ(g[1].atlas_origin.z % 16, 0u);
    const uint32_t end0 = (g[0].atlas_origin.z + g[0].dims_offset.z + 15) / 16 * 16;
    EXPECT_GE(g[1].atlas_origin.z, end0 + 16) << "a coarsest texel of zeros between the grids";
    EXPECT_GE(e.depth, g[1].atlas_origin.z + g[1].dims_offset.z);
    EXPECT_EQ(run.renderer->resources().get("density_atlas").mip_levels, 5u);
}

// Lights whose shadow rays coincide march once: the copies (in the same group of four and
// in a later group, read back from the buffer) equal their source byte for byte, and the
// whole buffer equals marching every light.
TEST(VolumeRaymarch, LightsSharingADirectionMarchOnceWithTheSameResult) {
    const Light a = directional({0.2f, -1, 0.1f}), p = point({0.03f, 1.7f, 0.02f}), b = directional({-0.5f, -1, 0});
    Light a_dimmer = a;
    a_dimmer.intensity = 0.25f;
    Slab s(6, {a, p, b, a_dimmer, p, b});
    std::vector<uint32_t> vis[2];
    uint32_t stride = 0;
    for (int share = 0; share < 2; ++share) {
        MethodRun run(s.scene, s.assets, "volume-raymarch", {{"grid_resolution", 64}, {"share_directions", share == 1}});
        vis[share] = run.get<uint32_t>("light_visibility");
        stride = run.renderer->setup().visibility_stride;
    }
    ASSERT_EQ(stride, 2u);
    EXPECT_EQ(vis[0], vis[1]);
    const uint32_t nv = uint32_t(s.assets.grooms[0].vertex_count());
    int differ = 0;
    for (uint32_t v = 0; v < nv; ++v) {
        for (uint32_t l = 0; l < 3; ++l)
            ASSERT_EQ(visibility(vis[1], stride, v, l + 3), visibility(vis[1], stride, v, l)) << "vertex " << v;
        differ += visibility(vis[1], stride, v, 0) != visibility(vis[1], stride, v, 2);
    }
    EXPECT_GT(differ, 0) << "the two directions must give different shadows";
}

// merge_splat adds the overlapping deposits of a segment's consecutive steps, and of a strand's
// consecutive segments (neighbouring lanes), before their atomic: every voxel's fixed-point sum
// is the same integer, so the density is the same to the bit, on segments many voxels long
// along an axis, diagonal and reaching out of the grid (dropped there in both), and on a real
// groom with several steps a segment and with one. A merge that lost, doubled or misplaced a
// held deposit moves whole voxels.
TEST(DensityVolume, MergedSplatGivesTheSameDensityToTheBit) {
    Custom c;
    c.strand({-0.05f, 1.6f, 0.0f}, {0.05f, 1.6f, 0.0f}, 3, 2e-4f);
    c.strand({-0.05f, 1.55f, -0.05f}, {0.05f, 1.65f, 0.04f}, 4, 3e-4f);
    c.strand({0.02f, 1.5f, 0.03f}, {-0.03f, 1.62f, -0.02f}, 2, 1e-4f);
    for (int i = 0; i < 40; ++i) {
        float a = 0.15f * i;
        c.strand({0.04f * std::cos(a), 1.52f + 0.002f * i, 0.04f * std::sin(a)},
                 {-0.04f * std::sin(a), 1.58f, 0.04f * std::cos(a)}, 5, 1.5e-4f);
    }
    Scene small = load_scene(scene_path("small.json"), {"resolution=64,64"});
    SceneAssets small_assets = load_assets(small);
    // 0: the custom strands; 1: small.json, a few steps a segment; 2: small.json with voxels
    // longer than its segments (one step each, merged across segments only).
    for (int scene = 0; scene < 3; ++scene) {
        std::vector<VoxelGrid> g[2];
        for (int merge = 0; merge < 2; ++merge) {
            MethodRun run(scene ? small : c.scene, scene ? small_assets : c.assets, "volume-raymarch",
                          {{"grid_resolution", scene == 2 ? 12 : 96}, {"merge_splat", merge == 1}});
            g[merge] = run.volume().download(context(), run.renderer->resources());
        }
        ASSERT_EQ(g[0].size(), g[1].size());
        double total = 0;
        for (size_t i = 0; i < g[0].size(); ++i) {
            ASSERT_EQ(g[0][i].values, g[1][i].values) << "scene " << scene << " grid " << i;
            for (float v : g[0][i].values) total += v;
        }
        EXPECT_GT(total, 0.0);
    }
    // The custom strands' segments span many voxels, so their steps do overlap; small.json's
    // are shorter than a twelfth of its groom.
    const Groom& h = c.assets.grooms[0];
    EXPECT_GT(glm::length(h.positions[1] - h.positions[0]) / (0.1f / 94.f), 10.f);
    const Groom& sh = small_assets.grooms[0];
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : sh.positions) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    const float longest = glm::max(hi.x - lo.x, glm::max(hi.y - lo.y, hi.z - lo.z));
    EXPECT_LT(glm::length(sh.positions[1] - sh.positions[0]), longest / 12.f);
}
