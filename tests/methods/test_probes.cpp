// probes on the CPU (its shaders' basis code, shaders/methods/probes_basis.h) and on
// lavapipe (validation on): projections reproduce constants and hemispheres, reconstructions
// stay in [0, 1] where SH rings, the probe layout follows the strands, renders are bounded
// and darker than unshadowed, spacing 4 matches spacing 1 at less cost, more rays means
// less noise, and bad parameters give clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "methods/probes.h"
#include "pipeline/core/error.h"
#include "pipeline/renderer.h"

using namespace strandlab;
using namespace strandlab::shader;

namespace {

std::string scene_path(const std::string& name) { return std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/" + name; }

gpu::Context& context() {
    static gpu::Context ctx({"", true});
    return ctx;
}

struct MethodRun {
    std::unique_ptr<VisibilityMethod> method;
    std::unique_ptr<Renderer> renderer;
    std::vector<gpu::PassTime> times;
    MethodRun(const Scene& scene, const SceneAssets& assets, const std::string& name, const nlohmann::json& params = {},
              const RenderOptions& options = {}) {
        method = create_method(name);
        method->configure(params.is_null() ? nlohmann::json::object() : params);
        renderer = std::make_unique<Renderer>(context(), scene, assets, *method, options);
        times = renderer->run_frame(0);
    }
    ~MethodRun() { EXPECT_EQ(context().validation_messages, 0) << "Vulkan validation messages were reported"; }
    template <typename T>
    std::vector<T> get(const std::string& buffer) { return gpu::download<T>(context(), renderer->resources().get(buffer)); }
    double pass_ms(const std::string& pass) const {
        for (auto& t : times)
            if (t.name == pass) return t.ms;
        ADD_FAILURE() << "no pass " << pass;
        return 0;
    }
};

const uint32_t kBases[] = {PROBES_SH2, PROBES_SH3, PROBES_SG};
const float kSharpness = 4.f;

// The directions of probe `probe`'s rays, as the trace shader makes them.
std::vector<glm::vec3> probe_rays(uint32_t probe, uint32_t n, uint32_t seed = 1) {
    std::vector<glm::vec3> d;
    glm::vec4 q = probes_rotation(probe, seed);
    for (uint32_t j = 0; j < n; ++j) d.push_back(probes_ray_direction(q, j, n));
    return d;
}

std::vector<glm::vec3> fibonacci(uint32_t n) {
    std::vector<glm::vec3> d;
    for (uint32_t j = 0; j < n; ++j) d.push_back(probes_fibonacci(j, n));
    return d;
}

// Unclamped reconstruction (to show where clamping matters).
float unclamped(uint32_t basis, const std::vector<float>& c, glm::vec3 d) {
    float b[9];
    probes_basis_eval(basis, kSharpness, d, b);
    float v = 0;
    for (size_t i = 0; i < c.size(); ++i) v += c[i] * b[i];
    return v;
}

template <typename F>
std::vector<float> values(const std::vector<glm::vec3>& dirs, F f) {
    std::vector<float> v;
    for (auto& d : dirs) v.push_back(f(d));
    return v;
}

float visibility(const std::vector<uint32_t>& vis, uint32_t stride, uint32_t v, uint32_t l) {
    return float((vis[size_t(v) * stride + l / 4] >> (8 * (l % 4))) & 255u) / 255.f;
}

// Mean |difference| of all shadow-casting lights' visibility bytes, in [0, 1].
double mean_abs_diff(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b, uint32_t stride, uint32_t nv,
                     const std::vector<LightGpu>& lights) {
    double d = 0;
    int n = 0;
    for (uint32_t l = 0; l < lights.size(); ++l) {
        if (lights[l].radiance_shadows.w < 0.5f) continue;
        for (uint32_t v = 0; v < nv; ++v, ++n) d += std::abs(visibility(a, stride, v, l) - visibility(b, stride, v, l));
    }
    return d / std::max(n, 1);
}

}  // namespace

TEST(ProbesBasis, RayDirectionsAreUnitStratifiedAndDifferPerProbe) {
    auto a = probe_rays(0, 32), b = probe_rays(1, 32), a2 = probe_rays(0, 32);
    glm::vec3 mean(0.f);
    for (uint32_t j = 0; j < 32; ++j) {
        EXPECT_NEAR(glm::length(a[j]), 1.f, 1e-5f);
        EXPECT_EQ(a[j], a2[j]) << "deterministic";
        mean += a[j] / 32.f;
    }
    // A rotated stratified set stays balanced (a random one of 32 averages |mean| ~ 0.1).
    EXPECT_LT(glm::length(mean), 0.02f);
    EXPECT_GT(glm::length(a[0] - b[0]), 1e-3f) << "neighbouring probes use differently turned sets";
    EXPECT_NE(probe_rays(0, 32, 2)[0], a[0]) << "the seed changes the rotations";
}

TEST(ProbesBasis, ConstantReconstructsExactlyInEveryBasis) {
    for (uint32_t basis : kBases)
        for (float value : {1.f, 0.37f})
            for (uint32_t probe : {0u, 17u}) {
                auto dirs = probe_rays(probe, 32);
                auto c = probes_project(basis, kSharpness, dirs, values(dirs, [&](glm::vec3) { return value; }));
                ASSERT_EQ(c.size(), probes_coeff_count(basis));
                for (auto& d : fibonacci(200))
                    ASSERT_NEAR(unclamped(basis, c, d), value, 2e-4f) << "basis " << basis << " probe " << probe;
            }
}

TEST(ProbesBasis, HemisphereStepGivesASmoothApproximationWithTheSameIntegral) {
    auto step = [](glm::vec3 d) { return d.z > 0.f ? 1.f : 0.f; };
    auto dense = fibonacci(4000);
    for (uint32_t basis : kBases)
        for (uint32_t rays : {32u, 4096u}) {
            auto dirs = rays == 4096 ? fibonacci(4096) : probe_rays(5, rays);
            auto c = probes_project(basis, kSharpness, dirs, values(dirs, step));
            double integral = 0, integral_unclamped = 0, err = 0;
            float max_jump = 0;
            for (auto& d : dense) {
                integral += probes_reconstruct(basis, kSharpness, c, d) * 4.0 * M_PI / dense.size();
                integral_unclamped += unclamped(basis, c, d) * 4.0 * M_PI / dense.size();
                err += std::abs(probes_reconstruct(basis, kSharpness, c, d) - step(d)) / dense.size();
            }
            // Smooth: across the step's edge the reconstruction changes by little per degree.
            for (float th = 0.f; th < 180.f; th += 1.f) {
                auto dir = [](float deg) {
                    float r = glm::radians(deg);
                    return glm::vec3(std::sin(r) * 0.6f, std::sin(r) * 0.8f, std::cos(r));
                };
                max_jump = std::max(max_jump, std::abs(probes_reconstruct(basis, kSharpness, c, dir(th + 1.f)) -
                                                      probes_reconstruct(basis, kSharpness, c, dir(th))));
            }
            std::string what = "basis " + std::to_string(basis) + ", " + std::to_string(rays) + " rays";
            // The fit keeps the rays' estimate of the integral, 4 pi * (fraction of rays lit),
            // exactly; that estimate is close to 2 pi (a stratified set), exact for dense sets.
            double lit = 0;
            for (auto& d : dirs) lit += step(d) / dirs.size();
            EXPECT_NEAR(integral_unclamped, 4.0 * M_PI * lit, 2e-3 * 2.0 * M_PI) << what;
            EXPECT_NEAR(lit, 0.5, rays == 4096 ? 1e-3 : 0.07) << what;
            EXPECT_NEAR(integral, 2.0 * M_PI, (rays == 4096 ? 0.03 : 0.12) * 2.0 * M_PI) << what;
            EXPECT_LT(max_jump, 0.05f) << what;
            EXPECT_GT(probes_reconstruct(basis, kSharpness, c, {0, 0, 1}), 0.8f) << what;
            EXPECT_LT(probes_reconstruct(basis, kSharpness, c, {0, 0, -1}), 0.2f) << what;
            EXPECT_LT(err, 0.2) << what;
        }
}

TEST(ProbesBasis, SharpLobeRingsButTheEvaluationStaysInUnitRange) {
    // A narrow visible cone (and its complement, a narrow occluder): low orders ring
    // beyond [0, 1]; the evaluation the lookup uses clamps.
    auto dirs = fibonacci(4096);
    auto dense = fibonacci(3000);
    for (uint32_t basis : kBases)
        for (bool hole : {false, true}) {
            auto f = [&](glm::vec3 d) { return (d.z > 0.95f) != hole ? 1.f : 0.f; };
            auto c = probes_project(basis, kSharpness, dirs, values(dirs, f));
            float lo = 1e9f, hi = -1e9f, clo = 1e9f, chi = -1e9f;
            for (auto& d : dense) {
                float u = unclamped(basis, c, d), v = probes_reconstruct(basis, kSharpness, c, d);
                lo = std::min(lo, u);
                hi = std::max(hi, u);
                clo = std::min(clo, v);
                chi = std::max(chi, v);
                ASSERT_TRUE(std::isfinite(v));
            }
            if (basis != PROBES_SG) {  // SH rings: below 0 around a lit cone, above 1 around a hole
                if (!hole) {
                    EXPECT_LT(lo, -0.005f) << "the hard case must be hard (basis " << basis << ")";
                } else {
                    EXPECT_GT(hi, 1.005f) << "the hard case must be hard (basis " << basis << ")";
                }
            }
            EXPECT_GE(clo, 0.f);
            EXPECT_LE(chi, 1.f);
        }
    // Non-finite coefficients do not escape as out-of-range values either (NaN aside).
    std::vector<float> big(9, 1e30f);
    float v = probes_reconstruct(PROBES_SH3, kSharpness, big, glm::normalize(glm::vec3(1, 2, 3)));
    EXPECT_TRUE(v >= 0.f && v <= 1.f);
}

TEST(ProbesBasis, SgGramInverseInvertsTheNumericalGram) {
    auto gi = probes_sg_gram_inverse(kSharpness);
    auto dirs = fibonacci(20000);
    double g[9][9] = {};
    for (auto& d : dirs) {
        float b[9];
        probes_basis_eval(PROBES_SG, kSharpness, d, b);
        for (int i = 0; i < 9; ++i)
            for (int j = 0; j < 9; ++j) g[i][j] += b[i] * b[j] * 4.0 * M_PI / dirs.size();
    }
    for (int i = 0; i < 9; ++i)
        for (int j = 0; j < 9; ++j) {
            double p = 0;
            for (int k = 0; k < 9; ++k) p += gi[i * 9 + k] * g[k][j];
            EXPECT_NEAR(p, i == j ? 1.0 : 0.0, 2e-3) << i << "," << j;
        }
}

TEST(ProbesLayout, AProbeEveryNVerticesAndAtEachStrandEnd) {
    Groom g;
    std::vector<glm::vec3> pts(17, glm::vec3(0.f)), one(1, glm::vec3(0.f)), four(4, glm::vec3(0.f));
    g.add_strand(pts);
    g.add_strand(one);
    g.add_strand(four);
    auto l = probes_layout({&g}, {100}, 5);
    std::vector<uint32_t> want = {100, 105, 110, 115, 116, 117, 118, 121};
    EXPECT_EQ(l.probe_vertex, want);
    ASSERT_EQ(l.vertex_probe.size(), 22u);
    EXPECT_EQ(l.vertex_probe[0], 0u);
    EXPECT_EQ(l.vertex_probe[4], 0u);
    EXPECT_EQ(l.vertex_probe[5], 1u);
    EXPECT_EQ(l.vertex_probe[15], 3u);
    EXPECT_EQ(l.vertex_probe[16], 4u);  // the strand's last vertex is its own probe
    EXPECT_EQ(l.vertex_probe[17], 5u);  // a one-vertex strand
    EXPECT_EQ(l.vertex_probe[18], 6u);
    EXPECT_EQ(l.vertex_probe[20], 6u);
    EXPECT_EQ(l.vertex_probe[21], 7u);
    auto all = probes_layout({&g}, {0}, 1);
    EXPECT_EQ(all.probe_vertex.size(), 22u);
    for (uint32_t v = 0; v < 22; ++v) EXPECT_EQ(all.vertex_probe[v], v);
    EXPECT_EQ(probes_layout({&g}, {0}, 4).probe_vertex.size(), 5u + 1u + 2u);
}

TEST(Probes, SmallSceneIsBoundedAndDarkerThanUnshadowed) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=128,128", "grooms[0].material.dual_scattering=false"});  // single scattering: never brighter than unshadowed
    SceneAssets assets = load_assets(scene);
    Image lit;
    std::vector<glm::vec3> shaded_lit;
    {
        MethodRun run(scene, assets, "unshadowed");
        lit = run.renderer->read_image();
        shaded_lit = run.renderer->read_shaded();
    }
    MethodRun run(scene, assets, "probes");
    Image img = run.renderer->read_image();
    auto shaded = run.renderer->read_shaded();
    auto vis = run.get<uint32_t>("light_visibility");
    auto lights = frame_lights(scene, 0);
    uint32_t stride = run.renderer->setup().visibility_stride, nv = uint32_t(assets.grooms[0].vertex_count());
    auto& m = static_cast<ProbesMethod&>(*run.method);
    EXPECT_EQ(m.probe_count(), 2048u * 5u) << "17 vertices per strand: probes at 0, 4, 8, 12, 16";
    auto report = m.report();
    EXPECT_EQ(report["memory_bytes"]["probe_coeffs"], 2048u * 5u * 4u * 4u);
    EXPECT_EQ(report["probes"], 2048u * 5u);
    auto coeffs = run.get<float>("probe_coeffs");
    for (float c : coeffs) ASSERT_TRUE(std::isfinite(c));
    double mean = 0;
    int casting = 0;
    for (uint32_t l = 0; l < lights.size(); ++l) {
        bool casts = lights[l].radiance_shadows.w > 0.5f;
        casting += casts;
        for (uint32_t v = 0; v < nv; ++v) {
            if (!casts) {
                ASSERT_EQ(visibility(vis, stride, v, l), 1.f) << "light " << l << " casts no shadows";
            } else {
                mean += visibility(vis, stride, v, l);
            }
        }
    }
    mean /= double(nv) * casting;
    std::printf("[ measured ] small.json: mean visibility %.3f\n", mean);
    EXPECT_LT(mean, 0.95) << "some light is blocked inside the groom";
    EXPECT_GT(mean, 0.2) << "not black everywhere";
    double sum_lit = 0, sum = 0;
    for (uint32_t v = 0; v < nv; ++v)
        for (int c = 0; c < 3; ++c) {
            ASSERT_TRUE(std::isfinite(shaded[v][c]));
            ASSERT_LE(shaded[v][c], shaded_lit[v][c] * 1.0001f + 1e-7f) << "vertex " << v;
            sum_lit += shaded_lit[v][c];
            sum += shaded[v][c];
        }
    EXPECT_LT(sum, 0.95 * sum_lit);
    int darker = 0;
    for (size_t i = 0; i < lit.data.size(); ++i) {
        ASSERT_TRUE(std::isfinite(img.data[i]));
        ASSERT_LE(img.data[i], lit.data[i] + 1e-5f) << "value " << i;
        darker += img.data[i] < lit.data[i] - 1e-3f;
    }
    EXPECT_GT(darker, 300) << "hair pixels are darker";
}

TEST(Probes, EveryBasisDarkensTheHairAlike) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=64,64", "grooms[0].procedural.strands=512"});
    SceneAssets assets = load_assets(scene);
    auto lights = frame_lights(scene, 0);
    std::vector<uint32_t> sh2;
    uint32_t stride = 0, nv = uint32_t(assets.grooms[0].vertex_count());
    for (std::string basis : {"sh2", "sh3", "sg"}) {
        MethodRun run(scene, assets, "probes", {{"basis", basis}});
        auto vis = run.get<uint32_t>("light_visibility");
        stride = run.renderer->setup().visibility_stride;
        EXPECT_EQ(static_cast<ProbesMethod&>(*run.method).coeff_count(), basis == "sh2" ? 4u : 9u);
        double mean = 0;
        for (uint32_t v = 0; v < nv; ++v) mean += visibility(vis, stride, v, 0) / nv;
        EXPECT_LT(mean, 0.95) << basis;
        EXPECT_GT(mean, 0.2) << basis;
        std::printf("[ measured ] %s: mean visibility of light 0 %.3f\n", basis.c_str(), mean);
        if (basis == "sh2") sh2 = vis;
        else EXPECT_LT(mean_abs_diff(vis, sh2, stride, nv, lights), 0.12) << basis << " vs sh2";
    }
}

TEST(Probes, TrackTheVolumeRaymarchAndSh3TracksItCloser) {
    // Same volume, same steps: the probes' directional visibility approximates the march
    // towards the light; a higher order loses less of it to angular blur.
    Scene scene = load_scene(scene_path("small.json"), {"resolution=32,32", "grooms[0].procedural.strands=512"});
    SceneAssets assets = load_assets(scene);
    auto lights = frame_lights(scene, 0);
    uint32_t nv = uint32_t(assets.grooms[0].vertex_count());
    MethodRun march(scene, assets, "volume-raymarch", {{"steps", 24}});
    auto ref = march.get<uint32_t>("light_visibility");
    uint32_t stride = march.renderer->setup().visibility_stride;
    std::map<std::string, double> err;
    for (std::string basis : {"sh2", "sh3"}) {
        MethodRun run(scene, assets, "probes", {{"basis", basis}, {"rays", 128}, {"spacing", 2}});
        err[basis] = mean_abs_diff(run.get<uint32_t>("light_visibility"), ref, stride, nv, lights);
    }
    std::printf("[ measured ] |probes - volume-raymarch|: sh2 %.4f, sh3 %.4f\n", err["sh2"], err["sh3"]);
    EXPECT_LT(err["sh2"], 0.15);
    EXPECT_LT(err["sh3"], err["sh2"]);
}

TEST(Probes, SpacingFourMatchesSpacingOneAtLessTraceCost) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=64,64", "grooms[0].procedural.strands=768"});
    SceneAssets assets = load_assets(scene);
    auto lights = frame_lights(scene, 0);
    uint32_t nv = uint32_t(assets.grooms[0].vertex_count());
    MethodRun one(scene, assets, "probes", {{"spacing", 1}});
    MethodRun four(scene, assets, "probes", {{"spacing", 4}});
    MethodRun one_b(scene, assets, "probes", {{"spacing", 1}, {"seed", 2}});
    uint32_t stride = one.renderer->setup().visibility_stride;
    auto v1 = one.get<uint32_t>("light_visibility"), v4 = four.get<uint32_t>("light_visibility"),
         v1b = one_b.get<uint32_t>("light_visibility");
    double d14 = mean_abs_diff(v1, v4, stride, nv, lights), noise = mean_abs_diff(v1, v1b, stride, nv, lights);
    // The talk: "one probe per four vertices ... very similar to one probe per one vertex".
    EXPECT_LT(d14, 0.04) << "spacing 1 vs 4";
    EXPECT_LT(d14, 1.5 * noise + 0.01) << "spacing 1 vs 4 differs about as much as two seeds (" << noise << ")";
    EXPECT_GT(static_cast<ProbesMethod&>(*one.method).probe_count(),
              3u * static_cast<ProbesMethod&>(*four.method).probe_count());
    // The trace cost follows the probe count asserted above; its time is for benchmarks, not
    // for a unit test (on an H100 this small scene is launch-bound: 0.51 vs 0.51 ms).
    std::printf("[ measured ] spacing 1 vs 4: %.4f, seed 1 vs 2: %.4f; probes_trace %.2f vs %.2f ms\n", d14, noise,
                one.pass_ms("probes_trace"), four.pass_ms("probes_trace"));
}

TEST(Probes, MoreRaysLessNoiseBetweenSeeds) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=64,64", "grooms[0].procedural.strands=256"});
    SceneAssets assets = load_assets(scene);
    auto lights = frame_lights(scene, 0);
    uint32_t nv = uint32_t(assets.grooms[0].vertex_count());
    std::map<int, double> noise;
    std::map<int, double> image_noise;
    for (int rays : {8, 128}) {
        MethodRun a(scene, assets, "probes", {{"rays", rays}, {"seed", 1}});
        MethodRun b(scene, assets, "probes", {{"rays", rays}, {"seed", 7}});
        uint32_t stride = a.renderer->setup().visibility_stride;
        noise[rays] = mean_abs_diff(a.get<uint32_t>("light_visibility"), b.get<uint32_t>("light_visibility"), stride,
                                    nv, lights);
        Image ia = a.renderer->read_image(), ib = b.renderer->read_image();
        double d = 0;
        for (size_t i = 0; i < ia.data.size(); ++i) d += std::abs(ia.data[i] - ib.data[i]);
        image_noise[rays] = d;
    }
    std::printf("[ measured ] seed noise, visibility: 8 rays %.4f, 128 rays %.4f; image: %.3f, %.3f\n", noise[8],
                noise[128], image_noise[8], image_noise[128]);
    EXPECT_GT(noise[8], 0.0);
    EXPECT_LT(noise[128], 0.5 * noise[8]) << "visibility: 8 rays " << noise[8] << ", 128 rays " << noise[128];
    EXPECT_LT(image_noise[128], 0.5 * image_noise[8]) << "image: 8 rays " << image_noise[8] << ", 128 rays " << image_noise[128];
}

TEST(Probes, BadParametersGiveClearErrors) {
    Scene scene = load_scene(scene_path("small.json"), {"resolution=32,32", "grooms[0].procedural.strands=64"});
    SceneAssets assets = load_assets(scene);
    auto expect_error = [&](const nlohmann::json& params, const std::string& words) {
        auto m = create_method("probes");
        try {
            m->configure(params);  // the table refuses most
            Renderer r(context(), scene, assets, *m, {});
            FAIL() << "expected an error for " << params.dump();
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        }
    };
    expect_error({{"basis", "xyz"}}, "parameter 'basis' must be one of sh2 | sh3 | sg");
    expect_error({{"spacing", 0}}, "parameter 'spacing' must be an integer 1..64 (got 0)");
    expect_error({{"rays", 0}}, "parameter 'rays' must be an integer 1..1024 (got 0)");
    expect_error({{"steps", 0}}, "parameter 'steps'");
    expect_error({{"grid_resolution", 257}}, "parameter 'grid_resolution' must be an integer 2..256 (got 257)");
    expect_error({{"sharpness", 0.0}}, "parameter 'sharpness' must be a number [0.5, 64]");
    expect_error({{"start_offset", -1.0}}, "start_offset");
    expect_error({{"seed", -3}}, "parameter 'seed' must be an integer 0..4294967295 (got -3)");
    expect_error({{"trace_lanes", 6}}, "trace_lanes 6 is not a power of two");
    expect_error({{"trace_lanes", 16}}, "parameter 'trace_lanes' must be an integer 1..8 (got 16)");
    auto m = create_method("probes");
    EXPECT_THROW(m->configure({{"basis", 2}}), Error);
    EXPECT_THROW(m->configure({{"resolution", 64}}), Error) << "resolution is a scene key, not a parameter";
}

// trace_lanes splits a probe's rays among adjacent lanes that sum their projections by
// shuffles: the coefficients are one lane's up to the order of the float sums, on two grids
// and with a ray count no lane count divides (lanes without a last ray add nothing). A lane
// that summed the wrong neighbour, or dropped or doubled a ray, moves whole coefficients.
TEST(Probes, TraceLanesShareAProbesRaysWithTheSameCoefficients) {
    Scene scene = load_scene(scene_path("small-overflow.json"), {"resolution=64,64"});
    SceneAssets assets = load_assets(scene);
    std::vector<float> coeffs[3];
    const uint32_t lanes[3] = {1, 4, 8};
    for (int i = 0; i < 3; ++i) {
        MethodRun run(scene, assets, "probes", {{"grid_resolution", 48}, {"rays", 13}, {"trace_lanes", lanes[i]}});
        EXPECT_EQ(run.method->report()["trace_lanes"].get<uint32_t>(), lanes[i]);
        coeffs[i] = run.get<float>("probe_coeffs");
    }
    double worst = 0, shadowed = 0;
    for (int i = 1; i < 3; ++i) {
        ASSERT_EQ(coeffs[i].size(), coeffs[0].size());
        for (size_t k = 0; k < coeffs[0].size(); ++k) worst = std::max(worst, double(std::abs(coeffs[i][k] - coeffs[0][k])));
    }
    // Coefficient 0 of sh2 is 0.282 x 4 pi x the mean visibility (3.54 when every ray is lit).
    for (size_t k = 0; k < coeffs[0].size(); k += 4) shadowed += coeffs[0][k] < 3.0f;
    EXPECT_LT(worst, 1e-5) << "largest coefficient difference";
    EXPECT_GT(shadowed, 0.2 * coeffs[0].size() / 4) << "the scene has shadowed probes to compare";
}

// The trace samples the density from the 3D image copy (density_image, the default) or from
// the buffer: the visibility bytes agree within the texture filter's precision, with two
// grids in the atlas (a wrong origin would move whole shadows, not a few bytes).
TEST(Probes, DensityImageMatchesTheBufferWithinTheFiltersPrecision) {
    Scene scene = load_scene(scene_path("small-overflow.json"), {"resolution=64,64"});
    SceneAssets assets = load_assets(scene);
    ASSERT_EQ(assets.grooms.size(), 2u);
    std::vector<uint32_t> vis[2];
    for (int image = 0; image < 2; ++image) {
        MethodRun run(scene, assets, "probes", {{"grid_resolution", 48}, {"density_image", image == 1}, {"cone", 0.0}});
        vis[image] = run.get<uint32_t>("light_visibility");
        auto report = run.method->report();
        EXPECT_EQ(report["memory_bytes"].contains("density_atlas"), image == 1);
        EXPECT_EQ(report["per_frame"].size(), image == 1 ? 6u : 5u);  // with probes_mark and probes_list
    }
    ASSERT_EQ(vis[0].size(), vis[1].size());
    int worst = 0;
    double sum = 0, lit = 0;
    for (size_t i = 0; i < vis[0].size(); ++i)
        for (int k = 0; k < 4; ++k) {
            const int a = int((vis[0][i] >> (8 * k)) & 255u), b = int((vis[1][i] >> (8 * k)) & 255u);
            worst = std::max(worst, std::abs(a - b));
            sum += std::abs(a - b);
            if (k == 0) lit += a / 255.0;
        }
    // Hardware trilinear weights have 8 fractional bits on most GPUs (lavapipe: exact).
    EXPECT_LE(worst, 4) << "largest byte difference";
    EXPECT_LT(sum / (4.0 * vis[0].size()), 0.25) << "mean byte difference";
    EXPECT_LT(lit / vis[0].size(), 0.97) << "the scene has shadows to compare";
}

// A ray standing for its cone (`cone`) reads the density's mip levels: over two grooms the
// visibility moves, but stays close to the rays' own (the cone averages the same hair).
TEST(Probes, ConesReadTheMipLevelsAndStayCloseToTheRays) {
    Scene scene = load_scene(scene_path("small-overflow.json"), {"resolution=64,64"});
    SceneAssets assets = load_assets(scene);
    std::vector<uint32_t> vis[2];
    for (int c = 0; c < 2; ++c) {
        MethodRun run(scene, assets, "probes", {{"grid_resolution", 48}, {"cone", c ? 0.74 : 0.0}});
        vis[c] = run.get<uint32_t>("light_visibility");
        const std::string read = run.method->report()["density_read"].get<std::string>();
        EXPECT_EQ(read.find("5 mip levels") != std::string::npos, c == 1) << read;
    }
    ASSERT_EQ(vis[0].size(), vis[1].size());
    double sum = 0, mean[2] = {0, 0};
    size_t moved = 0;
    for (size_t i = 0; i < vis[0].size(); ++i)
        for (int k = 0; k < 4; ++k) {
            const int a = int((vis[0][i] >> (8 * k)) & 255u), b = int((vis[1][i] >> (8 * k)) & 255u);
            sum += std::abs(a - b);
            moved += a != b;
            if (k == 0) mean[0] += a / 255.0 / vis[0].size(), mean[1] += b / 255.0 / vis[0].size();
        }
    std::printf("[ measured ] cone 0.74: mean byte difference %.2f, light 0's mean visibility %.3f -> %.3f\n",
                sum / (4.0 * vis[0].size()), mean[0], mean[1]);
    EXPECT_GT(moved, vis[0].size() / 10) << "the cone must read other levels than the rays";
    EXPECT_LT(sum / (4.0 * vis[0].size()), 12.0) << "mean byte difference";
    EXPECT_NEAR(mean[1], mean[0], 0.05);
    EXPECT_LT(mean[0], 0.97) << "the scene has shadows to compare";
}

TEST(Probes, UnderLodOnlyTheDrawnStrandsProbesAreTracedAndTheyAreAllTheLookupReads) {
    // LOD keeps 600 of small's 2048 strands. Every probe coefficient is overwritten with NaN
    // between two frames: the second frame's trace rewrites those of the drawn strands, and
    // every drawn vertex's probe (and its neighbour, which the lookup interpolates) must be
    // among them.
    Scene scene = load_scene(scene_path("small.json"),
                             {"resolution=64,64", "effects=[\"lod\"]", "lod.max_strands=600", "lod.min_strands=0"});
    SceneAssets assets = load_assets(scene);
    MethodRun run(scene, assets, "probes", {{"grid_resolution", 48}});
    const ModelInfo m = run.renderer->setup().models.at(0);
    ASSERT_LT(m.vertex_count, assets.grooms[0].vertex_count() / 2) << "LOD should draw a fraction of the strands";
    auto coeffs = run.get<float>("probe_coeffs");
    std::vector<float> nan(coeffs.size(), std::nanf(""));
    gpu::upload(context(), run.renderer->resources().get("probe_coeffs"), nan);
    run.renderer->run_frame(0);
    coeffs = run.get<float>("probe_coeffs");
    auto vertex_probe = run.get<uint32_t>("vertex_probe");
    const uint32_t n = run.method->report()["coefficients_per_probe"].get<uint32_t>();
    auto traced = [&](uint32_t probe) { return std::isfinite(coeffs[size_t(probe) * n]); };
    size_t untraced = 0, probes = coeffs.size() / n;
    for (uint32_t p = 0; p < probes; ++p) untraced += !traced(p);
    for (uint32_t v = m.first_vertex; v < m.first_vertex + m.vertex_count; ++v) {
        const uint32_t p = vertex_probe[v];
        ASSERT_TRUE(traced(p)) << "drawn vertex " << v << " reads probe " << p << ", which was not traced";
        if (p + 1 < probes && vertex_probe[v] == vertex_probe[std::min<size_t>(v + 1, vertex_probe.size() - 1)])
            ASSERT_TRUE(traced(p + 1)) << "drawn vertex " << v << " interpolates towards probe " << p + 1;
    }
    std::printf("%zu of %zu probes traced\n", probes - untraced, probes);
    EXPECT_GT(untraced, probes / 2) << "the undrawn strands' probes should be skipped";
    for (const Image& img = run.renderer->read_image(); float x : img.data) ASSERT_TRUE(std::isfinite(x));
}

TEST(Probes, TheListedTraceRunsOnTheProbesListedVerticesReadAndChangesNoVisibility) {
    // Occlusion culling lists the visible vertices; `listed` traces only the probes their
    // lookups read (probes_pair.glsl: the probe at or before a vertex, and the next one when
    // it interpolates). The same visibility for every listed vertex and the same image as
    // tracing every drawn probe; each read probe is in the list once; the list is shorter.
    Scene scene = load_scene(scene_path("small.json"), {"resolution=128,128", "effects=[\"occlusion-culling\"]",
                                                        "camera.target=[0.25,1.45,0.0]"});
    SceneAssets assets = load_assets(scene);
    RenderOptions keep;
    keep.alias_transients = false;  // the vertex list stays readable after the frame
    MethodRun all(scene, assets, "probes", {{"grid_resolution", 48}, {"listed", false}}, keep);
    MethodRun listed(scene, assets, "probes", {{"grid_resolution", 48}, {"listed", true}}, keep);
    EXPECT_FALSE(all.method->report()["listed"].get<bool>());
    ASSERT_TRUE(listed.method->report()["listed"].get<bool>());

    const ModelInfo m = listed.renderer->setup().models.at(0);
    const auto args = listed.get<glm::uvec4>("vertex_list_args");
    const auto vertex_list = listed.get<uint32_t>("vertex_list");
    const uint32_t count = args.at(0).w;
    ASSERT_GT(count, 0u);
    ASSERT_LT(count, m.vertex_count) << "the camera should cull some of small's hair";

    const auto list_args = listed.get<glm::uvec4>("probe_list_args");
    const auto probe_list = listed.get<uint32_t>("probe_list");
    const auto vertex_probe = listed.get<uint32_t>("vertex_probe");
    const auto probe_vertex = listed.get<uint32_t>("probe_vertex");
    const uint32_t probes = uint32_t(probe_vertex.size()), traced = list_args[0].w;
    const uint32_t lanes = listed.method->report()["trace_lanes"].get<uint32_t>();  // lanes a probe
    EXPECT_EQ(list_args[0].x, (traced * lanes + 63) / 64);
    std::vector<int> in_list(probes, 0);
    for (uint32_t k = 0; k < traced; ++k) ++in_list.at(probe_list[k]);
    for (uint32_t p = 0; p < probes; ++p) ASSERT_LE(in_list[p], 1) << "probe " << p << " is listed twice";

    const auto va = all.get<uint32_t>("light_visibility"), vb = listed.get<uint32_t>("light_visibility");
    const uint32_t stride = listed.renderer->setup().visibility_stride;
    std::vector<char> read(probes, 0);
    for (uint32_t k = 0; k < count; ++k) {
        const uint32_t v = m.first_vertex + vertex_list[listed.renderer->models().at(0).render.x + k];
        // The lookup's pair, computed here from the layout (not from the shader's helper).
        const uint32_t p = vertex_probe[v], a = probe_vertex[p];
        read[p] = 1;
        if (v > a && p + 1 < probes && probe_vertex[p + 1] > a) read[p + 1] = 1;
        for (uint32_t w = 0; w < stride; ++w)
            ASSERT_EQ(va[size_t(v) * stride + w], vb[size_t(v) * stride + w]) << "listed vertex " << v;
    }
    size_t needed = 0;
    for (uint32_t p = 0; p < probes; ++p) {
        needed += read[p];
        ASSERT_EQ(in_list[p], int(read[p])) << "probe " << p << (read[p] ? " is read but not traced" : " is traced but never read");
    }
    std::printf("%u of %u vertices listed; %u of %u probes traced\n", count, m.vertex_count, traced, probes);
    EXPECT_EQ(needed, traced);
    const Image ia = all.renderer->read_image(), ib = listed.renderer->read_image();
    ASSERT_EQ(ia.data.size(), ib.data.size());
    EXPECT_EQ(ia.data, ib.data) << "the composed images differ";

    // A dispatch of more groups than a row holds (hero's: 73,728 of 65,535) comes in rows:
    // with rows of 7 groups, the same trace.
    const uint32_t groups = list_args[0].x;
    ASSERT_GT(groups, 7u * 2);
    MethodRun rows(scene, assets, "probes", {{"grid_resolution", 48}, {"listed", true}, {"trace_row_groups", 7}}, keep);
    const auto row_args = rows.get<glm::uvec4>("probe_list_args");
    EXPECT_EQ(row_args[0].x, 7u);
    EXPECT_EQ(row_args[0].y, (groups + 6) / 7);
    EXPECT_EQ(row_args[0].w, traced);
    const auto vr = rows.get<uint32_t>("light_visibility");  // unlisted vertices' words are not written
    for (uint32_t k = 0; k < count; ++k) {
        const uint32_t v = m.first_vertex + vertex_list[listed.renderer->models().at(0).render.x + k];
        for (uint32_t w = 0; w < stride; ++w)
            ASSERT_EQ(vr[size_t(v) * stride + w], vb[size_t(v) * stride + w]) << "listed vertex " << v;
    }
    EXPECT_EQ(rows.renderer->read_image().data, ib.data);
}
