// The DFTL simulation (Mueller et al. 2012): inextensibility, head collisions against the
// SDF, hanging under gravity, determinism, and the SDF itself (CPU fallback, file round trip).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>

#include "effects_fixture.h"
#include "pipeline/core/error.h"
#include "pipeline/core/sdf_grid.h"
#include "pipeline/effects/simulation.h"

using namespace strandlab;
using namespace strandlab::test;

namespace {
std::string sim_scene(const std::string& tag, const std::function<void(nlohmann::json&)>& more = {}) {
    return edited_scene("small.json", tag, [&](nlohmann::json& j) {
        j["grooms"][0]["procedural"]["strands"] = 256;
        j["effects"] = {"simulation"};
        j["simulation"] = {{"substeps", 4}, {"sdf_resolution", 48}, {"density_resolution", 0}};
        if (more) more(j);
    });
}
// The simulated positions (second half of sim_pos) after frames 0..n-1.
std::vector<glm::vec3> simulate(FrameRun& run, int frames) {
    for (int f = 1; f < frames; ++f) run.renderer->run_frame(float(f));
    auto all = run.get<glm::vec4>("sim_pos");
    size_t nv = all.size() / 2;
    std::vector<glm::vec3> out;
    for (size_t i = 0; i < nv; ++i) out.push_back(glm::vec3(all[nv + i]));
    return out;
}
// The largest distance between two runs' vertices.
double max_difference(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
    double d = 0;
    for (size_t i = 0; i < a.size() && i < b.size(); ++i) d = std::max<double>(d, glm::length(a[i] - b[i]));
    return d;
}
// The largest difference between two runs' velocities (both halves of sim_vel).
double max_velocity_difference(FrameRun& a, FrameRun& b) {
    auto va = a.get<glm::vec4>("sim_vel"), vb = b.get<glm::vec4>("sim_vel");
    double d = 0;
    for (size_t i = 0; i < va.size() && i < vb.size(); ++i) d = std::max<double>(d, glm::length(glm::vec3(va[i] - vb[i])));
    return d;
}
// The vertices within 1.5 collision margins of the head: those the collisions hold.
size_t resting_on_head(const std::vector<glm::vec3>& p, const DenseSdf& sdf, float margin) {
    size_t n = 0;
    for (const glm::vec3& v : p) n += sdf.sample(v) < 1.5f * margin;
    return n;
}
// The worst relative segment-length error and the deepest penetration of the head (m).
struct Worst { float length = 0.f, penetration = 0.f; };
Worst worst_of(const std::vector<glm::vec3>& p, const Groom& g, const DenseSdf& sdf) {
    Worst w;
    for (size_t st = 0; st < g.strand_count(); ++st)
        for (uint32_t v = g.strand_offsets[st] + 1; v < g.strand_offsets[st + 1]; ++v) {
            float rest = glm::length(g.positions[v] - g.positions[v - 1]);
            w.length = std::max(w.length, std::abs(glm::length(p[v] - p[v - 1]) - rest) / rest);
            w.penetration = std::max(w.penetration, -sdf.sample(p[v]));
        }
    return w;
}
// Two scenes simulated for 25 frames (100 steps, the hair resting on the head): both runs,
// their results, the largest distance between them and how many of b's vertices rest on the
// head (within 1.5 margins).
struct Pair {
    std::unique_ptr<FrameRun> a, b;
    std::vector<glm::vec3> pa, pb;
    double diff = 0;
    size_t touching = 0;
    float margin = 0;
};
const SimulationEffect& sim_effect(FrameRun& run);
Pair simulate_pair(const std::string& scene_a, const std::string& scene_b) {
    Pair r;
    r.a = std::make_unique<FrameRun>(scene_a, std::vector<std::string>{"resolution=32,32"});
    r.b = std::make_unique<FrameRun>(scene_b, std::vector<std::string>{"resolution=32,32"});
    r.pa = simulate(*r.a, 25);
    r.pb = simulate(*r.b, 25);
    r.diff = max_difference(r.pa, r.pb);
    r.margin = r.b->scene.simulation.collision_margin;
    r.touching = resting_on_head(r.pb, sim_effect(*r.b).sdf(), r.margin);
    return r;
}
// lavapipe filters images in full precision; hardware texture units weigh with 8 bits.
bool exact_filter(FrameRun& run) { return run.ctx->device_name().find("llvmpipe") != std::string::npos; }
const SimulationEffect& sim_effect(FrameRun& run) {
    for (auto& e : run.renderer->graph().effects())
        if (auto* s = dynamic_cast<const SimulationEffect*>(e.get())) return *s;
    throw std::runtime_error("no simulation effect");
}
}  // namespace

TEST(Simulation, KeepsLengthsAndStaysOutOfTheHead) {
  for (bool image : {false, true})
  for (bool gradient : {false, true}) {
    SCOPED_TRACE(fmt::format("the SDF from its {}, {}", image ? "3D image" : "buffer",
                             gradient ? "its gradient channels" : "central differences"));
    FrameRun run(sim_scene(fmt::format("sim_len_{}_{}", image, gradient),
                           [&](nlohmann::json& j) {
                               j["simulation"]["sdf_image"] = image;
                               j["simulation"]["sdf_gradient"] = gradient;
                           }),
                 {"resolution=64,64"});
    auto p = simulate(run, 25);  // 25 frames x 4 substeps = 100 steps
    const Groom& g = run.assets.grooms[0];
    const DenseSdf& sdf = sim_effect(run).sdf();
    ASSERT_EQ(sdf.source, "cpu");  // the runtime library: no OpenVDB builder installed
    float moved = 0.f;
    for (size_t st = 0; st < g.strand_count(); ++st) {
        EXPECT_EQ(p[g.strand_offsets[st]], g.positions[g.strand_offsets[st]]);  // roots pinned
        for (uint32_t v = g.strand_offsets[st]; v < g.strand_offsets[st + 1]; ++v) {
            ASSERT_TRUE(finite(p[v]));
            moved = std::max(moved, glm::length(p[v] - g.positions[v]));
        }
    }
    const Worst w = worst_of(p, g, sdf);
    const float worst_len = w.length, worst_pen = w.penetration;
    // Without skinning the simulation writes `positions`: its result and each vertex's radius
    // (which the wavefront carries in sim_vel.w to store the vec4 whole).
    auto drawn = run.get<glm::vec4>("positions");
    ASSERT_EQ(drawn.size(), p.size());
    size_t wrong = 0;
    for (size_t v = 0; v < p.size(); ++v)
        wrong += glm::vec3(drawn[v]) != p[v] || drawn[v].w != g.radius(v, run.scene.grooms[0].material.radius);
    EXPECT_EQ(wrong, 0u) << "vertices whose `positions` entry is not the simulated position and the radius";
    std::printf("100 steps: worst segment length error %.2e (relative), deepest penetration %.2e m, largest move %.3f m\n",
                worst_len, worst_pen, moved);
    EXPECT_GT(moved, 0.01f);        // the hair did fall
    EXPECT_LT(worst_len, 0.01f);    // each segment within 1% of its rest length
    EXPECT_LT(worst_pen, 0.001f);   // no vertex more than 1 mm inside the head
  }
}

TEST(Simulation, TheSdfImageStaysCloseToTheBuffer) {
    // The hair resting on the head must end up where the buffer puts it: to 1e-5 m where the
    // filter weighs in full precision (lavapipe: 5e-7 m measured), within one collision margin
    // where the texture unit weighs with 8 bits (an H100: 0.76 mm after these 100 steps of
    // contact, results/perf/h100-2026-12-23c/; both pass the length and penetration checks
    // of KeepsLengthsAndStaysOutOfTheHead).
    auto scene = [&](bool image) {
        return sim_scene(image ? "sim_sdf_image" : "sim_sdf_buffer",
                         [&](nlohmann::json& j) { j["simulation"]["sdf_image"] = image; });
    };
    const Pair r = simulate_pair(scene(true), scene(false));
    ASSERT_EQ(r.pa.size(), r.pb.size());
    std::printf("image vs buffer after 100 steps: max difference %.3g m; %zu of %zu vertices within 1.5 margins of the head\n",
                r.diff, r.touching, r.pa.size());
    EXPECT_GT(r.touching, r.pa.size() / 20) << "the hair should rest on the head (collisions exercised)";
    EXPECT_LE(r.diff, exact_filter(*r.a) ? 1e-5 : double(r.margin)) << r.a->ctx->device_name();
}

TEST(Simulation, TheSdfGradientStaysCloseToCentralDifferences) {
    // The gradient the grid stores (its voxels' central differences, interpolated) against
    // central differences of the interpolated distance: the same push-out direction up to the
    // interpolation, so the resting hair ends within one collision margin of it (1.5 mm on
    // lavapipe; on an H200 1.51 mm with the SDF from the buffer, 1.22 mm from the 8-bit-filtered image,
    // results/perf/h200-2026-12-24f/gpu-tests-call2.txt). A wrong gradient channel fails
    // KeepsLengthsAndStaysOutOfTheHead's penetration bound instead.
    // Newton steps until outside the margin (collision_tolerance 0): with the default tolerance a
    // first step's direction is seldom corrected by a second, so the two gradients' difference
    // grows further (2.2 mm after these 100 steps on lavapipe at 0.05, against 1.5 mm at 0).
    const double tolerance = 0.0;
    for (bool image : {false, true}) {
        auto scene = [&](bool gradient) {
            return sim_scene(fmt::format("sim_grad_{}_{}", image, gradient), [&](nlohmann::json& j) {
                j["simulation"]["sdf_image"] = image;
                j["simulation"]["sdf_gradient"] = gradient;
                j["simulation"]["collision_tolerance"] = tolerance;
            });
        };
        const Pair r = simulate_pair(scene(true), scene(false));
        ASSERT_EQ(r.pa.size(), r.pb.size());
        std::printf("SDF from the %s: gradient channels vs central differences, max difference %.3g m; %zu of %zu "
                    "vertices within 1.5 margins of the head\n",
                    image ? "image" : "buffer", r.diff, r.touching, r.pa.size());
        EXPECT_GT(r.touching, r.pa.size() / 20) << "the hair should rest on the head (collisions exercised)";
        EXPECT_GT(r.diff, 0.0) << "the gradient channels were not read";
        EXPECT_LE(r.diff, double(r.margin)) << (image ? "image" : "buffer");
    }
}

TEST(Simulation, FewerCollisionStepsStayCloseToFullSteps) {
    // One Newton step a collision, or a tolerance that ends the steps just inside the margin
    // (0.05 is the default): the resting hair ends within one margin of 3 steps without a
    // tolerance, keeps its lengths and stays out of the head (KeepsLengthsAndStaysOutOfTheHead's
    // bounds).
    struct Case { int steps; double tolerance; };
    for (const Case c : {Case{1, 0.0}, Case{3, 0.05}}) {
        auto scene = [&](const Case& k) {
            return sim_scene(fmt::format("sim_steps_{}_{}", k.steps, k.tolerance), [&](nlohmann::json& j) {
                j["simulation"]["collision_steps"] = k.steps;
                j["simulation"]["collision_tolerance"] = k.tolerance;
            });
        };
        const Pair r = simulate_pair(scene(c), scene(Case{3, 0.0}));
        ASSERT_EQ(r.pa.size(), r.pb.size());
        const Worst w = worst_of(r.pa, r.a->assets.grooms[0], sim_effect(*r.b).sdf());
        std::printf("%d collision steps, tolerance %.2f: max difference %.3g m from 3 steps without; length error %.2e, "
                    "deepest penetration %.2e m; %zu of %zu vertices within 1.5 margins of the head\n",
                    c.steps, c.tolerance, r.diff, w.length, w.penetration, r.touching, r.pa.size());
        EXPECT_GT(r.touching, r.pa.size() / 20) << "the hair should rest on the head (collisions exercised)";
        EXPECT_GT(r.diff, 0.0) << "the setting was not read";
        EXPECT_LE(r.diff, double(r.margin));
        EXPECT_LT(w.length, 0.01f);
        EXPECT_LT(w.penetration, 0.001f);
    }
}

TEST(Simulation, TheHalfSdfImageStaysCloseToTheFloatImage) {
    // sdf_half: the image's texels in 16-bit floats (11 significant bits: near the head, where
    // distances are millimetres, a few micrometres at most). The resting hair ends within one
    // collision margin of the 32-bit image's, with and without the gradient channels.
    for (bool gradient : {false, true}) {
        auto scene = [&](bool half) {
            return sim_scene(fmt::format("sim_half_{}_{}", gradient, half), [&](nlohmann::json& j) {
                j["simulation"]["sdf_gradient"] = gradient;
                j["simulation"]["sdf_half"] = half;
            });
        };
        const Pair r = simulate_pair(scene(true), scene(false));
        ASSERT_TRUE(sim_effect(*r.a).sdf_image_half());
        ASSERT_FALSE(sim_effect(*r.b).sdf_image_half());
        ASSERT_EQ(r.pa.size(), r.pb.size());
        std::printf("half vs float SDF image (gradient %d): max difference %.3g m; %zu of %zu vertices within 1.5 "
                    "margins of the head\n", int(gradient), r.diff, r.touching, r.pa.size());
        EXPECT_GT(r.touching, r.pa.size() / 20) << "the hair should rest on the head (collisions exercised)";
        EXPECT_GT(r.diff, 0.0) << "the half image was not read";
        EXPECT_LE(r.diff, double(r.margin));
    }
}

TEST(Simulation, TheWavefrontKeepsStrandsOfEveryLength) {
    // Strands of 1 to 23 segments side by side in one subgroup (a .hair file written here):
    // each lane of the wavefront runs its own strand's length while the shuffles stay uniform.
    const uint32_t strands = 64;
    std::vector<uint16_t> segments(strands);
    std::vector<float> xyz;
    for (uint32_t s = 0; s < strands; ++s) {
        segments[s] = uint16_t(1 + (s * 7) % 23);
        const float a = 6.2831853f * float(s) / float(strands);
        const glm::vec3 root(0.12f * std::cos(a), 1.6f, 0.12f * std::sin(a)), out(std::cos(a), 0.2f, std::sin(a));
        for (uint32_t v = 0; v <= segments[s]; ++v) {
            const glm::vec3 p = root + 0.01f * float(v) * glm::normalize(out);
            xyz.insert(xyz.end(), {p.x, p.y, p.z});
        }
    }
    const std::string hair = ::testing::TempDir() + "strandlab_sim_lengths.hair";
    {
        std::ofstream f(hair, std::ios::binary);
        char header[128] = {};
        const uint32_t words[4] = {strands, uint32_t(xyz.size() / 3), 3u /* segments, points */, 0u};
        std::memcpy(header, "HAIR", 4);
        std::memcpy(header + 4, words, sizeof(words));
        f.write(header, sizeof(header));
        f.write(reinterpret_cast<const char*>(segments.data()), std::streamsize(segments.size() * 2));
        f.write(reinterpret_cast<const char*>(xyz.data()), std::streamsize(xyz.size() * 4));
    }
    for (int substeps : {4, 3}) {
        auto scene = [&](const std::string& st) {
            return sim_scene(fmt::format("sim_lengths_{}_{}", substeps, st), [&](nlohmann::json& j) {
                j["grooms"][0].erase("procedural");
                j["grooms"][0]["file"] = hair;
                j["effects"] = {"skinning", "simulation", "wind"};
                j["wind"] = {{"direction", {1.0, 0.0, 0.3}}, {"strength", 3.0}, {"turbulence", 0.6}};
                j["simulation"]["state"] = st;
                j["simulation"]["substeps"] = substeps;
            });
        };
        FrameRun a(scene("wavefront"), {"resolution=32,32"}), b(scene("global"), {"resolution=32,32"});
        ASSERT_EQ(sim_effect(a).state(), SimState::Wavefront);
        auto pa = simulate(a, 6), pb = simulate(b, 6);
        ASSERT_EQ(pa.size(), xyz.size() / 3);
        ASSERT_EQ(pa.size(), pb.size());
        double moved = 0;
        for (size_t i = 0; i < pa.size(); ++i)
            moved = std::max<double>(moved, glm::length(pa[i] - glm::vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2])));
        const double dv = max_velocity_difference(a, b);
        std::printf("strands of 1 to 23 segments, %d substeps: max difference %.3g m, %.3g m/s; max motion %.3g m\n",
                    substeps, max_difference(pa, pb), dv, moved);
        EXPECT_GT(moved, 1e-3) << "the hair should move";
        EXPECT_EQ(max_difference(pa, pb), 0.0) << substeps << " substeps";
        EXPECT_EQ(dv, 0.0) << substeps << " substeps";
    }
}


TEST(Simulation, SdfWithGradientHoldsCentralDifferences) {
    // A linear field: central differences are exact inside, one-sided halves at the borders
    // (where sample() clamps to the outermost centres).
    DenseSdf sdf;
    sdf.origin = glm::vec3(-1.f, 0.f, 2.f);
    sdf.voxel = 0.25f;
    sdf.dims = glm::uvec3(5, 4, 3);
    const glm::vec3 slope(0.3f, -0.8f, 0.5f);
    for (uint32_t k = 0; k < sdf.dims.z; ++k)
        for (uint32_t j = 0; j < sdf.dims.y; ++j)
            for (uint32_t i = 0; i < sdf.dims.x; ++i)
                sdf.values.push_back(glm::dot(slope, sdf.origin + (glm::vec3(i, j, k) + 0.5f) * sdf.voxel));
    const auto g = sdf.with_gradient();
    ASSERT_EQ(g.size(), sdf.values.size());
    for (uint32_t k = 0; k < sdf.dims.z; ++k)
        for (uint32_t j = 0; j < sdf.dims.y; ++j)
            for (uint32_t i = 0; i < sdf.dims.x; ++i) {
                const size_t v = i + sdf.dims.x * (j + sdf.dims.y * k);
                EXPECT_EQ(g[v].x, sdf.values[v]);
                const glm::uvec3 c(i, j, k);
                for (int a = 0; a < 3; ++a) {
                    const bool border = c[a] == 0 || c[a] + 1 == sdf.dims[a];
                    EXPECT_NEAR(g[v][a + 1], (border ? 0.5f : 1.f) * slope[a], 1e-5f) << i << j << k << " axis " << a;
                }
            }
}

TEST(Simulation, StrandsHangDownUnderGravityAlone) {
    // No head to collide with: each strand must end up hanging straight below its root.
    auto file = sim_scene("sim_hang", [](nlohmann::json& j) {
        j["grooms"][0].erase("attach_to");
        j["meshes"] = nlohmann::json::array();
        j["simulation"]["air_drag"] = 8.0;
    });
    FrameRun run(file, {"resolution=32,32"});
    auto p = simulate(run, 60);
    const Groom& g = run.assets.grooms[0];
    double mean_down = 0;
    float worst_down = 1.f;
    for (size_t st = 0; st < g.strand_count(); ++st) {
        uint32_t r = g.strand_offsets[st], tip = g.strand_offsets[st + 1] - 1;
        float len = 0.f;
        for (uint32_t v = r + 1; v <= tip; ++v) len += glm::length(g.positions[v] - g.positions[v - 1]);
        float down = (p[r].y - p[tip].y) / len;  // 1: tip exactly one strand length below the root
        mean_down += down;
        worst_down = std::min(worst_down, down);
    }
    mean_down /= double(g.strand_count());
    std::printf("hanging: mean (root.y - tip.y) / length %.4f, worst %.4f\n", mean_down, worst_down);
    EXPECT_GT(mean_down, 0.97);
    EXPECT_GT(worst_down, 0.9f);
}

TEST(Simulation, IsDeterministicAndRepeatsAFrameExactly) {
    auto file = sim_scene("sim_det");
    FrameRun a(file, {"resolution=32,32"}), b(file, {"resolution=32,32"});
    auto pa = simulate(a, 8), pb = simulate(b, 8);
    ASSERT_EQ(pa.size(), pb.size());
    for (size_t i = 0; i < pa.size(); ++i) ASSERT_EQ(pa[i], pb[i]) << i;
    // Re-running frame 7 (warm-up / timing) starts from the same committed state.
    a.renderer->run_frame(7.f);
    auto again = a.get<glm::vec4>("sim_pos");
    for (size_t i = 0; i < pa.size(); ++i) ASSERT_EQ(glm::vec3(again[pa.size() + i]), pa[i]) << i;
}

TEST(Simulation, CpuSdfIsSignedDistanceToTheHead) {
    Scene s = load_scene(scene_path("small.json"));
    SceneAssets a = load_assets(s);
    const Mesh& head = a.meshes[0];
    DenseSdf sdf = compute_sdf_cpu(head, sdf_layout(head.bounds(), 40));
    // Inside the skull (its centre) negative, far outside positive, on a vertex ~0.
    EXPECT_LT(sdf.sample(glm::vec3(0, 1.5f, 0)), -0.5f * sdf.band);
    EXPECT_NEAR(sdf.sample(glm::vec3(0, 1.5f, 0.3f)), sdf.band, 1e-6f);
    for (size_t v = 0; v < head.positions.size(); v += 97) EXPECT_LT(std::abs(sdf.sample(head.positions[v])), 0.6f * sdf.voxel);
    // Just outside along the normal: about that distance.
    glm::vec3 q = head.positions[500] + 0.5f * sdf.band * head.normals[500];
    EXPECT_NEAR(sdf.sample(q), 0.5f * sdf.band, 0.3f * sdf.voxel);

    std::string file = ::testing::TempDir() + "strandlab_head.sdf";
    write_sdf(file, sdf);
    DenseSdf back = read_sdf(file);
    EXPECT_EQ(back.dims, sdf.dims);
    EXPECT_EQ(back.values, sdf.values);
    std::FILE* f = std::fopen(file.c_str(), "r+b");
    std::fseek(f, 0, SEEK_SET);
    std::fputs("XXXX", f);
    std::fclose(f);
    EXPECT_THROW(read_sdf(file), Error);
}

TEST(Simulation, SceneParametersAreValidated) {
    auto bad = [](const std::function<void(nlohmann::json&)>& edit, const std::string& needle) {
        auto file = edited_scene("small.json", "sim_bad", edit);
        try {
            load_scene(file);
            ADD_FAILURE() << "expected an error mentioning " << needle;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
            EXPECT_EQ(std::string(e.what()).rfind(file, 0), 0u) << e.what();
        }
    };
    bad([](auto& j) { j["effects"] = {"simulation"}; j["simulation"] = {{"substeps", 0}}; }, "simulation.substeps");
    bad([](auto& j) { j["effects"] = {"simulation"}; j["simulation"] = {{"dampin", 0.5}}; }, "simulation.dampin");
    bad([](auto& j) { j["simulation"] = {{"substeps", 2}}; }, "simulation");
    bad([](auto& j) { j["effects"] = {"simulation"}; j["simulation"] = {{"collision_steps", 0}}; }, "simulation.collision_steps");
    bad([](auto& j) { j["effects"] = {"simulation"}; j["simulation"] = {{"collision_tolerance", 1.5}}; },
        "simulation.collision_tolerance");
    bad([](auto& j) { j["effects"] = {"wind"}; }, "wind");
    bad([](auto& j) { j["effects"] = {"wind"}; j["wind"] = {{"strength", -1}}; }, "wind.strength");
    bad([](auto& j) { j["effects"] = {"wind"}; j["wind"] = {{"direction", {0, 0, 0}}}; }, "wind.direction");
}

TEST(Simulation, CollisionSkipGivesTheSameResult) {
    // Skipping the collision where the SDF's Lipschitz bound proves a vertex outside the
    // margin changes nothing: bit for bit where the SDF is the shader's trilinear interpolant
    // (and lavapipe's exact filter); within one margin where hardware filters weigh with 8
    // bits (their interpolant bends the bound by a few 1/256 of a voxel's change).
    for (bool image : {false, true}) {
        auto scene = [&](bool skip) {
            return sim_scene(fmt::format("sim_skip_{}_{}", image, skip), [&](nlohmann::json& j) {
                j["simulation"]["sdf_image"] = image;
                j["simulation"]["collision_skip"] = skip;
            });
        };
        FrameRun a(scene(true), {"resolution=32,32"}), b(scene(false), {"resolution=32,32"});
        auto pa = simulate(a, 25), pb = simulate(b, 25);
        ASSERT_EQ(pa.size(), pb.size());
        const double diff = max_difference(pa, pb);
        std::printf("SDF from the %s: skip vs test every vertex, max difference %.3g m\n", image ? "image" : "buffer", diff);
        const bool exact = !image || exact_filter(a);
        EXPECT_LE(diff, exact ? 0.0 : double(a.scene.simulation.collision_margin)) << (image ? "image" : "buffer");
    }
}

TEST(Simulation, StagedStateGivesTheGlobalMemoryResult) {
    // The substeps in workgroup memory, in private arrays and in the wavefront against the same
    // solver in global memory, with wind gusts, a turning head (the frame change) and, with 64
    // segments, fewer strands per workgroup (32 of 65 vertices exceed lavapipe's 32 KiB). The
    // wavefront also with 3 substeps (2 lanes a strand, a second round of one), 16 (8 lanes,
    // two rounds) and 4 on at most 2 lanes (wavefront_lanes: two rounds of two).
    struct Case { const char* state; int segments; int substeps; int lanes = 0; };
    const Case cases[] = {{"workgroup", 16, 4}, {"workgroup", 64, 4}, {"private", 16, 4},  {"private", 64, 4},
                          {"wavefront", 16, 4}, {"wavefront", 64, 4}, {"wavefront", 16, 3}, {"wavefront", 16, 16},
                          {"wavefront", 16, 4, 2}};
    for (const Case& c : cases) {
        auto scene = [&](const std::string& st) {
            return sim_scene(fmt::format("sim_state_{}_{}_{}_{}", c.segments, c.substeps, c.lanes, st), [&](nlohmann::json& j) {
                j["grooms"][0]["procedural"]["segments"] = c.segments;
                j["effects"] = {"skinning", "simulation", "wind"};
                j["wind"] = {{"direction", {1.0, 0.0, 0.3}}, {"strength", 3.0}, {"turbulence", 0.6}};
                j["meshes"][0]["animation"] = {{"pivot", {0, 1.32, 0}},
                                               {"rotate_deg", {{"keys", {{0, {0, 0, 0}}, {10, {10, 30, -5}}}}}}};
                j["simulation"]["state"] = st;
                j["simulation"]["substeps"] = c.substeps;
                j["simulation"]["wavefront_lanes"] = c.lanes;
            });
        };
        FrameRun a(scene(c.state), {"resolution=32,32"}), b(scene("global"), {"resolution=32,32"});
        auto pa = simulate(a, 6), pb = simulate(b, 6);
        ASSERT_EQ(pa.size(), pb.size());
        if (std::string(c.state) == "wavefront") ASSERT_EQ(sim_effect(a).state(), SimState::Wavefront) << "fell back";
        const double diff = max_difference(pa, pb);
        double moved = 0;
        auto first = a.get<glm::vec4>("sim_rest");
        for (size_t i = 0; i < pa.size(); ++i) moved = std::max<double>(moved, glm::length(pa[i] - glm::vec3(first[i])));
        // Velocities too: the wavefront hands them from lane to lane.
        const double dv = max_velocity_difference(a, b);
        std::printf("%s, %d segments, %d substeps, lanes %d: max difference %.3g m, %.3g m/s; max motion %.3g m\n",
                    c.state, c.segments, c.substeps, c.lanes, diff, dv, moved);
        EXPECT_GT(moved, 1e-3) << "the hair should move";
        EXPECT_LE(diff, 1e-6) << c.state << ", " << c.segments << " segments, " << c.substeps << " substeps";
        EXPECT_LE(dv, 1e-5) << c.state << ", " << c.segments << " segments, " << c.substeps << " substeps";
    }
}
