// The exact-visibility reference: fibre crossings and mesh blocking of every (vertex,
// light) shadow ray, the table's layout (global vertex order, frame_lights() order, the
// environment's directions), its 8-bit packing, and the pipeline frame rendered with it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "methods/reference/exact_visibility_method.h"
#include "methods/reference/visibility_reference.h"
#include "pipeline/core/assets.h"
#include "pipeline/core/error.h"
#include "pipeline/core/hair_material.h"
#include "pipeline/io/offline/exr_io.h"
#include "pipeline/renderer.h"

namespace strandlab {
namespace {

constexpr float kQuantum = 1.f / 255.f;

// Straight strands from a to b, `segments` segments each, uniform radius r.
struct StrandSpec {
    glm::vec3 a, b;
};
void add_groom(Scene& scene, SceneAssets& assets, const std::vector<StrandSpec>& strands, float r, int segments,
               float melanin = 0.5f) {
    GroomDesc desc;
    desc.name = "g" + std::to_string(scene.grooms.size());
    desc.material.radius = r;
    desc.material.melanin = melanin;
    scene.grooms.push_back(desc);
    Groom g;
    g.name = desc.name;
    g.strand_offsets.push_back(0);
    for (const StrandSpec& s : strands) {
        for (int i = 0; i <= segments; ++i) g.positions.push_back(glm::mix(s.a, s.b, float(i) / segments));
        g.strand_offsets.push_back(uint32_t(g.positions.size()));
    }
    assets.grooms.push_back(std::move(g));
}

// A square of side `size` centred at c, perpendicular to n.
void add_quad(Scene& scene, SceneAssets& assets, glm::vec3 c, glm::vec3 n, float size) {
    scene.meshes.push_back(MeshDesc{"quad" + std::to_string(scene.meshes.size())});
    glm::vec3 u = glm::normalize(glm::cross(n, std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0)));
    glm::vec3 v = glm::cross(n, u);
    float h = 0.5f * size;
    Mesh m;
    m.name = scene.meshes.back().name;
    m.positions = {c - h * u - h * v, c + h * u - h * v, c + h * u + h * v, c - h * u + h * v};
    m.normals.assign(4, n);
    m.indices = {0, 1, 2, 0, 2, 3};
    assets.meshes.push_back(m);
}

Light directional(glm::vec3 travels) {
    Light l;
    l.type = LightType::Directional;
    l.direction = travels;
    return l;
}

Light point(glm::vec3 at) {
    Light l;
    l.type = LightType::Point;
    l.position = at;
    return l;
}

// Lower strand along x at y = 0 with vertices every 0.25 in [-1, 1]; upper strand at y = 0.1
// over x in [-0.4, 0.4]: lower vertices at |x| <= 0.25 lie under it, |x| >= 0.5 do not.
void two_strands(Scene& scene, SceneAssets& assets) {
    add_groom(scene, assets, {{{-1, 0, 0}, {1, 0, 0}}, {{-0.4f, 0.1f, 0}, {0.4f, 0.1f, 0}}}, 0.01f, 8);
}

TEST(VisibilityReference, StrandUnderAnotherKeepsOneFibreTransmittance) {
    Scene scene;
    SceneAssets assets;
    two_strands(scene, assets);
    scene.lights.push_back(directional({0, -1, 0}));  // light from above
    VisibilityStats st;
    VisibilityTable t = compute_exact_visibility(scene, assets, {}, &st);
    const float tf = fibre_transmittance(scene.grooms[0].material);
    ASSERT_GT(tf, 0.05f);
    ASSERT_LT(tf, 0.95f);
    ASSERT_EQ(t.vertex_count, 9u + 9u);
    ASSERT_EQ(t.light_count, 1u);
    const Groom& g = assets.grooms[0];
    for (uint32_t v = 0; v < 9; ++v) {
        float x = g.positions[v].x;
        float expect = std::abs(x) < 0.4f ? tf : 1.f;
        EXPECT_NEAR(t.at(v, 0), expect, kQuantum) << "lower vertex at x " << x;
    }
    for (uint32_t v = 9; v < 18; ++v) EXPECT_EQ(t.at(v, 0), 1.f) << "upper vertex " << v;  // own strand skipped
    EXPECT_EQ(st.rays, 18u);
    EXPECT_EQ(st.crossings, 3u);  // x = -0.25, 0, 0.25
    EXPECT_GT(st.rays_per_s(), 0.0);
}

TEST(VisibilityReference, CrossingsMultiplyWithTheCrossedGroomsMaterial) {
    // A vertex under a light-haired and a dark-haired strand (two grooms): t_light * t_dark;
    // under two strands of the dark groom: t_dark^2.
    Scene scene;
    SceneAssets assets;
    add_groom(scene, assets, {{{-1, 0, 0}, {1, 0, 0}}}, 0.01f, 8);  // receiver: x every 0.25
    add_groom(scene, assets, {{{-0.6f, 0.1f, 0}, {0.1f, 0.1f, 0}}}, 0.01f, 2, 0.1f);  // light, over x < 0.1
    add_groom(scene, assets, {{{-0.1f, 0.2f, 0}, {0.6f, 0.2f, 0}}, {{0.15f, 0.3f, 0}, {0.6f, 0.3f, 0}}}, 0.01f, 2,
              0.9f);  // dark: one strand over x > -0.1, a second over x > 0.15
    scene.lights.push_back(directional({0, -1, 0}));
    VisibilityTable t = compute_exact_visibility(scene, assets, {});
    const float tl = fibre_transmittance(scene.grooms[1].material), td = fibre_transmittance(scene.grooms[2].material);
    ASSERT_GT(tl, td + 0.05f);
    EXPECT_NEAR(t.at(2, 0), tl, kQuantum);       // x = -0.5
    EXPECT_NEAR(t.at(4, 0), tl * td, kQuantum);  // x = 0
    EXPECT_NEAR(t.at(5, 0), td * td, kQuantum);  // x = 0.25
    EXPECT_NEAR(t.at(7, 0), 1.f, kQuantum);      // x = 0.75
}

TEST(VisibilityReference, StrandCurlingBackOverTheVertexCountsTwice) {
    // Over the vertex at the origin, one strand passes at y = 0.1, turns, and passes again
    // at y = 0.2: two crossings of one strand (t^2). Near the turn (x = 0.45) the two passes
    // are consecutive segments 0.025 apart, more than a diameter: still two crossings.
    Scene scene;
    SceneAssets assets;
    add_groom(scene, assets, {{{0, 0, 0}, {0.45f, 0, 0}}}, 0.01f, 1);
    Groom& g = assets.grooms[0];
    g.add_strand({{-0.5f, 0.1f, 0}, {-0.2f, 0.1f, 0}, {0.1f, 0.1f, 0}, {0.3f, 0.1f, 0}, {0.5f, 0.15f, 0},
                  {0.3f, 0.2f, 0}, {0.1f, 0.2f, 0}, {-0.2f, 0.2f, 0}, {-0.5f, 0.2f, 0}});
    scene.lights.push_back(directional({0, -1, 0}));
    VisibilityStats st;
    VisibilityTable t = compute_exact_visibility(scene, assets, {}, &st);
    const float tf = fibre_transmittance(scene.grooms[0].material);
    EXPECT_NEAR(t.at(0, 0), tf * tf, kQuantum);
    EXPECT_NEAR(t.at(1, 0), tf * tf, kQuantum);
    EXPECT_EQ(st.crossings, 4u);
}

TEST(VisibilityReference, ObliqueRaysThroughJointsCrossOnce) {
    // A straight strand of many short segments (joints every 0.05) above a vertex; shadow
    // rays in many directions: one crossing exactly when the ray passes within r of the
    // axis, none otherwise, however close to a joint it passes.
    Scene scene;
    SceneAssets assets;
    const float r = 0.01f;
    add_groom(scene, assets, {{{0, -0.1f, 0}, {0, -0.1f, 0.001f}}, {{-1, 0, 0}, {1, 0, 0}}}, r, 40);
    EmbreeScene es(scene, assets);
    enable_ftz_daz();
    const glm::vec3 o(0, -0.1f, 0);
    int hits = 0, tested = 0;
    for (int i = 0; i < 2000; ++i) {
        // Directions towards the strand's plane y = 0 at x in [-0.8, 0.8], z near the axis.
        float x = -0.8f + 1.6f * float(i) / 2000.f, z = r * 2.f * (float((i * 7919) % 2000) / 2000.f - 0.5f) * 3.f;
        glm::vec3 dir = glm::normalize(glm::vec3(x, 0.1f, z) - o);
        // Distance of the ray from the axis (the x axis) where it meets it: the ray's
        // (y, z) moves along a line in the y-z plane; its distance from the origin of that plane.
        glm::vec2 p0(o.y, o.z), v(dir.y, dir.z);
        float dist = std::abs(p0.x * v.y - p0.y * v.x) / glm::length(v);
        if (std::abs(dist - r) < 1e-4f) continue;  // grazing the tube's silhouette
        shader::LightGpu light{glm::vec4(-dir, float(shader::LIGHT_DIRECTIONAL)), glm::vec4(0), glm::vec4(1)};
        ShadowRayResult res = trace_shadow_ray(es, scene, assets, o, light, {0, 0});
        ASSERT_FALSE(res.blocked);
        EXPECT_EQ(res.crossings_per_groom[0], dist < r ? 1u : 0u) << "x " << x << " z " << z << " dist " << dist;
        hits += dist < r;
        ++tested;
    }
    EXPECT_GT(hits, 500);
    EXPECT_GT(tested - hits, 300);
}

TEST(VisibilityReference, MeshBetweenVertexAndLightBlocks) {
    Scene scene;
    SceneAssets assets;
    two_strands(scene, assets);
    add_quad(scene, assets, {0, 0.5f, 0}, {0, 1, 0}, 4.f);  // a plane above both strands
    scene.lights.push_back(directional({0, -1, 0}));
    scene.lights.push_back(point({0.75f, 0.3f, 0}));  // below the plane: the plane is beyond it
    VisibilityTable t = compute_exact_visibility(scene, assets, {});
    for (uint32_t v = 0; v < t.vertex_count; ++v) EXPECT_EQ(t.at(v, 0), 0.f) << "vertex " << v;
    // Lower vertex at x = 0.75 sees the point light straight above it, clear of the upper strand.
    EXPECT_NEAR(t.at(7, 1), 1.f, kQuantum);
}

TEST(VisibilityReference, PointLightTracesOnlyUpToTheLight) {
    // A point light between the strands: the upper strand lies beyond it and casts nothing.
    Scene scene;
    SceneAssets assets;
    two_strands(scene, assets);
    scene.lights.push_back(point({0, 0.05f, 0}));
    scene.lights.push_back(point({0, 1.f, 0}));  // above both: the upper strand is in between
    VisibilityTable t = compute_exact_visibility(scene, assets, {});
    const float tf = fibre_transmittance(scene.grooms[0].material);
    EXPECT_EQ(t.at(4, 0), 1.f);               // x = 0, under the light
    EXPECT_NEAR(t.at(4, 1), tf, kQuantum);
}

TEST(VisibilityReference, LightFromWhereNothingIsGivesOne) {
    Scene scene;
    SceneAssets assets;
    two_strands(scene, assets);
    add_quad(scene, assets, {0, -0.5f, 0}, {0, 1, 0}, 4.f);  // a floor below
    scene.lights.push_back(directional({0, 0, -1}));  // from +z, where nothing is
    VisibilityTable t = compute_exact_visibility(scene, assets, {});
    for (float v : t.transmittance) EXPECT_EQ(v, 1.f);
}

TEST(VisibilityReference, OwnStrandDoesNotShadowItself) {
    // A vertical strand lit from straight above: every vertex's ray runs along its own fibre.
    Scene scene;
    SceneAssets assets;
    add_groom(scene, assets, {{{0, 0, 0}, {0, 1, 0}}}, 0.01f, 10);
    scene.lights.push_back(directional({0, -1, 0}));
    VisibilityTable t = compute_exact_visibility(scene, assets, {});
    for (float v : t.transmittance) EXPECT_EQ(v, 1.f);
}

TEST(VisibilityReference, EnvironmentIsItsEightDirections) {
    // One small occluder per environment direction in turn: exactly that column goes dark,
    // so column i traces environment_directions()[i].
    const std::vector<glm::vec3> dirs = environment_directions();
    ASSERT_EQ(dirs.size(), size_t(shader::ENV_DIRECTIONS));
    ASSERT_EQ(shader::ENV_DIRECTIONS, 8u);
    for (size_t i = 0; i < dirs.size(); ++i) {
        Scene scene;
        SceneAssets assets;
        add_groom(scene, assets, {{{0, 0, 0}, {0.01f, 0, 0}}}, 0.001f, 1);
        add_quad(scene, assets, 0.5f * dirs[i], dirs[i], 0.1f);
        Light env;
        env.type = LightType::Environment;
        scene.lights.push_back(env);
        scene.lights.push_back(directional({0, -1, 0}));  // after the environment
        std::vector<shader::LightGpu> lights = frame_lights(scene, 0.f);
        ASSERT_EQ(lights.size(), 9u);
        VisibilityTable t = compute_exact_visibility(scene, assets, {});
        ASSERT_EQ(t.light_count, 9u);
        ASSERT_EQ(t.transmittance.size(), size_t(t.vertex_count) * 9);
        for (uint32_t v = 0; v < t.vertex_count; ++v)
            for (uint32_t l = 0; l < 8; ++l) EXPECT_EQ(t.at(v, l), l == i ? 0.f : 1.f) << "dir " << i << " light " << l;
        // The scene's directional light comes after the environment's eight; no direction
        // is within the occluder's 6 degrees of straight up.
        EXPECT_EQ(t.at(0, 8), 1.f);
    }
}

TEST(VisibilityReference, TableCoversEveryVertexAndLightInGroomOrder) {
    // Two grooms and three lights, one of them casting no shadows (not traced: 1).
    Scene scene;
    SceneAssets assets;
    add_groom(scene, assets, {{{-1, 0, 0}, {1, 0, 0}}}, 0.01f, 8);                          // 9 vertices
    add_groom(scene, assets, {{{-0.4f, 0.1f, 0}, {0.4f, 0.1f, 0}}, {{2, 0, 0}, {3, 0, 0}}}, 0.01f, 4);  // 10
    scene.lights.push_back(directional({0, -1, 0}));
    Light off = directional({0, -1, 0});
    off.shadows = false;
    scene.lights.push_back(off);
    scene.lights.push_back(directional({0, 1, 0}));  // from below
    VisibilityStats st;
    VisibilityTable t = compute_exact_visibility(scene, assets, {}, &st);
    ASSERT_EQ(t.vertex_count, 19u);
    ASSERT_EQ(t.light_count, 3u);
    EXPECT_EQ(t.transmittance.size(), 19u * 3u);
    EXPECT_EQ(st.rays, 19u * 2u);
    const float tf = fibre_transmittance(scene.grooms[0].material);
    EXPECT_NEAR(t.at(4, 0), tf, kQuantum);  // groom 0, x = 0: under groom 1's first strand
    EXPECT_EQ(t.at(4, 1), 1.f);             // shadows: false
    EXPECT_EQ(t.at(4, 2), 1.f);
    EXPECT_EQ(t.at(9 + 2, 0), 1.f);         // groom 1, strand 0, x = 0: nothing above
    EXPECT_NEAR(t.at(9 + 2, 2), tf, kQuantum);  // lit from below through groom 0
    EXPECT_EQ(t.at(9 + 5 + 2, 2), 1.f);     // groom 1, strand 1: nothing below
}

// The procedural head with a straight groom, scaled as a whole by k (mesh, strands, fibre
// radius; directional light and environment unchanged).
Scene scaled_head_scene(double k) {
    nlohmann::json s = nlohmann::json::parse(R"({
      "name": "scaled", "resolution": [16, 16],
      "meshes": [ { "name": "head", "procedural": "head" } ],
      "grooms": [ { "name": "hair", "attach_to": "head",
                    "procedural": { "style": "straight", "strands": 2000, "segments": 8, "length": 0.2, "seed": 2 } } ],
      "lights": [ { "type": "directional", "direction": [-0.4, -0.6, -0.7] },
                  { "type": "environment", "color": [0.4, 0.45, 0.5] } ] })");
    s["meshes"][0]["transform"] = {{"translate", {0.0, 1.5 * k, 0.0}}, {"scale", k}};
    s["grooms"][0]["material"] = {{"radius", 1e-4 * k}};
    s["camera"] = {{"position", {0.0, 1.45 * k, 0.6 * k}}, {"target", {0.0, 1.45 * k, 0.0}},
                   {"near", 0.01 * k}, {"far", 50 * k}};
    return parse_scene(s, "scaled.json");
}

TEST(VisibilityReference, ScalingTheWholeSceneKeepsTheTable) {
    // Transmittance does not depend on the scene's units. Embree's absolute epsilons made it
    // do so: before EmbreeScene dropped false hits, normalized tiny normals and traced small
    // scenes at a power-of-two larger scale, the key light's transmittance moved by more
    // than 1e-3 on 8% of the vertices at 1e-2 and on 62% at 1e-6.
    const Scene base = scaled_head_scene(1.0);
    const SceneAssets base_assets = load_assets(base);
    const VisibilityTable ref = compute_exact_visibility(base, base_assets, {});
    for (double k : {1e-2, 1e-6, 1e3}) {
        const Scene scene = scaled_head_scene(k);
        const VisibilityTable t = compute_exact_visibility(scene, load_assets(scene), {});
        ASSERT_EQ(t.transmittance.size(), ref.transmittance.size());
        size_t moved = 0;
        for (size_t i = 0; i < t.transmittance.size(); ++i)
            moved += std::abs(t.transmittance[i] - ref.transmittance[i]) > kQuantum;
        // A few rays graze a fibre at the float rounding of their origin at any scale.
        EXPECT_LT(moved, t.transmittance.size() / 1000) << "scale " << k;
    }
}

// Stopping a ray once its transmittance is below half the 8-bit step must not change the
// packed table the shade pass reads, on a groom dense enough that many rays stop.
TEST(VisibilityReference, EarlyStopKeepsThePackedTableExact) {
    const std::string file = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json";
    Scene scene = load_scene(file, {"grooms[0].procedural.strands=1024", "grooms[0].material.melanin=0.95"});
    SceneAssets assets = load_assets(scene);
    VisibilityOptions full, early;
    full.stop_below = 0.f;
    VisibilityStats sf, se;
    VisibilityTable tf = compute_exact_visibility(scene, assets, full, &sf);
    VisibilityTable te = compute_exact_visibility(scene, assets, early, &se);
    EXPECT_EQ(sf.stopped, 0u);
    EXPECT_GT(se.stopped, se.rays / 100) << "the scene is too sparse to exercise the early stop";
    EXPECT_LT(se.queries, sf.queries);
    const uint32_t stride = (tf.light_count + 3) / 4;
    EXPECT_EQ(pack_visibility(tf, stride), pack_visibility(te, stride));
    // Where a ray stopped its float value is below the threshold, never above the full one's.
    for (size_t i = 0; i < tf.transmittance.size(); ++i) {
        if (te.transmittance[i] != tf.transmittance[i]) {
            ASSERT_LT(te.transmittance[i], kVisibilityStopBelow);
            ASSERT_LE(tf.transmittance[i], te.transmittance[i]);
        }
    }
}

TEST(VisibilityReference, PacksAsUnorm8x4WithOpaquePadding) {
    VisibilityTable t;
    t.vertex_count = 2;
    t.light_count = 5;
    t.transmittance = {0.f, 1.f, 0.5f, 0.2f, 0.999f, 1.f, 1.f, 1.f, 1.f, 0.f};
    std::vector<uint32_t> p = pack_visibility(t, 2);
    ASSERT_EQ(p.size(), 4u);
    EXPECT_EQ(p[0], 0x33'80'FF'00u);  // bytes l0..l3 from low to high: 0, 255, 128, 51
    EXPECT_EQ(p[1], 0xFF'FF'FF'FFu);  // 0.999 rounds to 255, padding 255
    EXPECT_EQ(p[2], 0xFF'FF'FF'FFu);
    EXPECT_EQ(p[3], 0xFF'FF'FF'00u);
    EXPECT_THROW(pack_visibility(t, 1), Error);
}

// Mean over pixels where `mask` is set.
double masked_mean(const Image& img, const std::vector<bool>& mask) {
    double sum = 0;
    size_t n = 0;
    for (size_t i = 0; i < img.pixel_count(); ++i)
        if (mask[i]) {
            for (int c = 0; c < 3; ++c) sum += img.data[i * 3 + c];
            ++n;
        }
    return n ? sum / (3.0 * double(n)) : 0.0;
}

// One frame; `shaded_mean` receives the mean per-vertex shaded radiance.
Image render_once(gpu::Context& ctx, const Scene& scene, const SceneAssets& assets, VisibilityMethod& method,
                  double* shaded_mean = nullptr) {
    Renderer r(ctx, scene, assets, method, RenderOptions{});
    r.run_frame(0.f);
    if (shaded_mean) {
        auto shaded = r.read_shaded();
        double sum = 0;
        for (auto& c : shaded) sum += c.x + c.y + c.z;
        *shaded_mean = sum / double(3 * std::max<size_t>(shaded.size(), 1));
    }
    return r.read_image();
}

TEST(ExactVisibilityMethod, SmallSceneIsFiniteAndDarkerOverHair) {
    const std::string file = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json";
    Scene scene = load_scene(file, {"resolution=128,128", "grooms[0].material.dual_scattering=false"});  // single scattering: never brighter
    SceneAssets assets = load_assets(scene);
    Scene bare = load_scene(file, {"resolution=128,128", "grooms=[]"});
    SceneAssets bare_assets = load_assets(bare);
    gpu::Context ctx({"", true});
    auto unshadowed = create_method("unshadowed");
    ExactVisibilityMethod exact;
    exact.set_progress(false);
    double su = 0, se = 0;
    Image u = render_once(ctx, scene, assets, *unshadowed, &su);
    Image e = render_once(ctx, scene, assets, exact, &se);
    Image b = render_once(ctx, bare, bare_assets, *unshadowed);
    EXPECT_EQ(ctx.validation_messages, 0);
    ASSERT_EQ(e.data.size(), u.data.size());
    for (float x : e.data) ASSERT_TRUE(std::isfinite(x));
    // Hair pixels: where the groom changes the unshadowed image.
    std::vector<bool> hair(u.pixel_count(), false);
    size_t n = 0;
    for (size_t i = 0; i < u.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            if (std::abs(u.data[i * 3 + c] - b.data[i * 3 + c]) > 1e-3f) hair[i] = true;
    for (bool h : hair) n += h;
    ASSERT_GT(n, 500u);
    const double mu = masked_mean(u, hair), me = masked_mean(e, hair);
    // The visible hair faces the key light, so the image darkens by little (1.6%); the
    // shaded vertices (40% of them behind the head from the key light) by much more.
    EXPECT_LT(me, 0.99 * mu) << "exact " << me << " unshadowed " << mu;
    EXPECT_LT(se, 0.8 * su) << "mean shaded radiance: exact " << se << " unshadowed " << su;
    EXPECT_GT(me, 0.0);
    // Shadowing only removes light: no pixel gets brighter.
    for (size_t i = 0; i < e.data.size(); ++i) EXPECT_LE(e.data[i], u.data[i] + 1e-4f) << "value " << i;
    const nlohmann::json rep = exact.report();
    EXPECT_EQ(rep["vertices"], assets.grooms[0].vertex_count());
    EXPECT_EQ(rep["lights"], 10);  // directional, point, the environment's 8
    EXPECT_EQ(rep["memory_bytes"], assets.grooms[0].vertex_count() * 3 * 4);
    EXPECT_GT(rep["rays_per_s"].get<double>(), 0.0);
}

// One strand in front of the camera, one light, no mesh: its own strand is skipped, so
// every entry is 1 and the frame must equal the unshadowed one.
void single_strand(Scene& scene, SceneAssets& assets) {
    scene.resolution = {64, 64};
    scene.camera.position = glm::vec3(0, 0, 1);
    scene.camera.target = glm::vec3(0);
    add_groom(scene, assets, {{{-0.1f, -0.1f, 0}, {0.1f, 0.12f, 0.02f}}}, 0.002f, 12);
    scene.lights.push_back(directional({-0.3f, -0.5f, -0.8f}));
}

TEST(ExactVisibilityMethod, AllVisibleEqualsUnshadowed) {
    Scene scene;
    SceneAssets assets;
    single_strand(scene, assets);
    VisibilityTable t = compute_exact_visibility(scene, assets, {});
    for (float v : t.transmittance) ASSERT_EQ(v, 1.f);
    gpu::Context ctx({"", true});
    auto unshadowed = create_method("unshadowed");
    ExactVisibilityMethod exact;
    Image u = render_once(ctx, scene, assets, *unshadowed);
    Image e = render_once(ctx, scene, assets, exact);
    EXPECT_EQ(ctx.validation_messages, 0);
    double lit = 0;
    for (size_t i = 0; i < u.data.size(); ++i) {
        EXPECT_NEAR(e.data[i], u.data[i], 1e-6f) << "value " << i;
        lit = std::max(lit, double(u.data[i]));
    }
    EXPECT_GT(lit, 0.0);  // the strand is on screen and lit
}

TEST(ExactVisibilityMethod, TableIsIndexedByGlobalVertexNotModelSlot) {
    // Groom 0 near, groom 1 far: the renderer's slots run far to near, so slot order is
    // the reverse of groom order, and the table must still land on groom order.
    Scene scene;
    SceneAssets assets;
    single_strand(scene, assets);                                                       // groom 0, z ~ 0
    add_groom(scene, assets, {{{-0.1f, 0.1f, -0.5f}, {0.1f, -0.1f, -0.5f}}}, 0.002f, 7);  // groom 1, farther
    const uint32_t n0 = uint32_t(assets.grooms[0].vertex_count()), n1 = uint32_t(assets.grooms[1].vertex_count());
    VisibilityTable t;
    t.vertex_count = n0 + n1;
    t.light_count = 1;
    t.transmittance.assign(n0, 0.f);       // groom 0 fully shadowed
    t.transmittance.resize(n0 + n1, 1.f);  // groom 1 fully lit
    gpu::Context ctx({"", true});
    ExactVisibilityMethod exact;
    exact.set_table(t, {});
    Renderer r(ctx, scene, assets, exact, RenderOptions{});
    r.run_frame(0.f);
    ASSERT_EQ(r.models().size(), 2u);
    ASSERT_EQ(r.models()[0].vertices.w, 1u);  // slot 0 (farthest) is groom 1: slots are reversed
    auto shaded = r.read_shaded();
    for (uint32_t v = 0; v < n0; ++v) EXPECT_EQ(glm::vec3(shaded[v]), glm::vec3(0.f)) << "groom 0 vertex " << v;
    float lit = 0;
    for (uint32_t v = n0; v < n0 + n1; ++v) lit = std::max(lit, shaded[v].x + shaded[v].y + shaded[v].z);
    EXPECT_GT(lit, 0.f);
    EXPECT_EQ(ctx.validation_messages, 0);
}

TEST(ExactVisibilityMethod, RejectsATableOfAnotherScene) {
    Scene scene;
    SceneAssets assets;
    single_strand(scene, assets);
    VisibilityTable t = compute_exact_visibility(scene, assets, {});
    t.vertex_count -= 1;
    t.transmittance.resize(size_t(t.vertex_count) * t.light_count);
    gpu::Context ctx({"", true});
    ExactVisibilityMethod exact;
    exact.set_table(t, {});
    EXPECT_THROW(Renderer(ctx, scene, assets, exact, RenderOptions{}), Error);
    ExactVisibilityMethod bad;
    EXPECT_THROW(bad.configure({{"threads", -1}}), Error);  // the method's table refuses it
}

TEST(ReferenceCommand, VisibilityKindWritesTheReferenceFiles) {
    const auto out = std::filesystem::temp_directory_path() / "strandlab_test_visibility_reference";
    std::filesystem::remove_all(out);
    const std::string cmd = std::string(STRANDLAB_BIN_DIR) + "/strandlab reference " + STRANDLAB_SOURCE_DIR +
                            "/experiments/scenes/small.json --kind visibility --set resolution=64,64 --out " +
                            out.string() + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    ExrAttributes attrs;
    Image img = read_exr(out / "reference.exr", &attrs);
    EXPECT_EQ(img.width, 64);
    for (float x : img.data) ASSERT_TRUE(std::isfinite(x));
    EXPECT_EQ(attrs["kind"], "visibility");
    EXPECT_EQ(attrs["scene"], "small");
    EXPECT_EQ(attrs["spp"], "1");
    // One ray per vertex and shadow-casting light (small.json: its point light casts none).
    const Scene scene = load_scene(std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json");
    const size_t vertices = load_assets(scene).grooms.at(0).vertex_count();
    size_t shadow_lights = 0;
    for (auto& l : frame_lights(scene, 0.f)) shadow_lights += l.radiance_shadows.w != 0.f;
    EXPECT_EQ(attrs["rays"], std::to_string(vertices * shadow_lights));
    EXPECT_EQ(attrs["scene_hash"].size(), 16u);
    EXPECT_GT(std::stod(attrs["rays_per_s"]), 0.0);
    EXPECT_GT(std::stod(attrs["time_s"]), 0.0);
    EXPECT_TRUE(std::filesystem::exists(out / "reference.png"));
    std::ifstream f(out / "reference.json");
    nlohmann::json j = nlohmann::json::parse(f);
    EXPECT_EQ(j["kind"], "visibility");
    EXPECT_EQ(j["scene_hash"], attrs["scene_hash"]);
    EXPECT_EQ(j["method_report"]["vertices"], vertices);
    std::filesystem::remove_all(out);
}

TEST(ReferenceCommand, VisibilityKindTracesTheFramesPoseOfAnAnimatedScene) {
    const auto out = std::filesystem::temp_directory_path() / "strandlab_test_visibility_reference_pose";
    std::filesystem::remove_all(out);
    const std::string cmd = std::string(STRANDLAB_BIN_DIR) + "/strandlab reference " + STRANDLAB_SOURCE_DIR +
                            "/experiments/scenes/head_turn.json --kind visibility --frame 3 --set resolution=32,18 "
                            "--set grooms[0].procedural.strands=128 --out " + out.string() + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream f(out / "reference.json");
    const nlohmann::json j = nlohmann::json::parse(f);
    EXPECT_EQ(j.at("pose"), "traced at the frame's skinned/simulated positions");
    EXPECT_EQ(j.at("frame"), 3.0);
    EXPECT_GT(j.at("rays").get<uint64_t>(), 0u);
}

// Under skinning the exact reference of a frame is that frame's pose: trace_current_pose
// traces the positions the renderer left (and the meshes at that frame), not the rest pose.
TEST(ExactVisibilityMethod, FollowsTheCurrentFramesPose) {
    const std::string file = std::string(STRANDLAB_SOURCE_DIR) + "/experiments/scenes/small.json";
    Scene scene = load_scene(file, {"resolution=32,32", "grooms[0].procedural.strands=256", "effects=[\"skinning\"]",
                                    "meshes[0].animation={\"pivot\":[0,1.5,0],\"blend\":[0,0],"
                                    "\"rotate_deg\":{\"keys\":[[0,[0,0,0]],[1,[0,90,0]]]}}"});
    SceneAssets assets = load_assets(scene);
    gpu::Context ctx({"", true});
    ExactVisibilityMethod exact;
    exact.set_progress(false);
    Renderer r(ctx, scene, assets, exact, RenderOptions{});
    r.run_frame(1.f);
    exact.trace_current_pose(ctx, r, scene, assets, 1.f);
    const auto traced = gpu::download<uint32_t>(ctx, r.resources().get("light_visibility"));
    // The same pose on the CPU: the skinning's twin and the animated head.
    const auto positions = gpu::download<glm::vec4>(ctx, r.resources().get("positions"));
    const SceneAssets pose = posed_assets(scene, assets, positions, 1.f);
    const uint32_t stride = r.setup().visibility_stride;
    VisibilityOptions at1;
    at1.frame = 1.f;
    EXPECT_EQ(traced, pack_visibility(compute_exact_visibility(scene, pose, at1), stride));
    const auto rest = pack_visibility(compute_exact_visibility(scene, assets, at1), stride);
    size_t differ = 0;
    for (size_t i = 0; i < rest.size(); ++i) differ += rest[i] != traced[i];
    EXPECT_GT(differ, rest.size() / 4) << "the turned head's shadows are elsewhere";
    // The posed head really turned: its mesh moved with the hair.
    float moved = 0.f;
    for (size_t v = 0; v < assets.meshes[0].positions.size(); ++v)
        moved = std::max(moved, glm::length(pose.meshes[0].positions[v] - assets.meshes[0].positions[v]));
    EXPECT_GT(moved, 0.05f);
    EXPECT_THROW(posed_assets(scene, assets, std::vector<glm::vec4>(positions.size() - 1), 1.f), Error);
    EXPECT_EQ(ctx.validation_messages, 0);
}

}  // namespace
}  // namespace strandlab
