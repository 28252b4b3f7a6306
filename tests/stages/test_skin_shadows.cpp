// The skin-shadows effect on lavapipe: hair darkens the head where it lies between the key
// light and the skin (never brightens), shadows:false lights are untouched, the effect's
// passes appear only when listed, and the density grid is shared with a method that builds one.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "frame_fixture.h"
#include "pipeline/core/error.h"
#include "pipeline/effects/skin_shadows.h"
#include "pipeline/io/image_io.h"
#include "graph_order.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;

namespace {

const std::string kRes = "resolution=128,128";
const std::string kEffect = "effects=[\"skin-shadows\"]";

size_t index_of(const std::vector<std::string>& v, const std::string& s) {
    return size_t(std::find(v.begin(), v.end(), s) - v.begin());
}

float luminance(const glm::vec4& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

}  // namespace

TEST(SkinShadows, PassesOnlyWhenListedAndInOrder) {
    FrameRun off(scene_path("small.json"), {"resolution=64,64"});
    auto names = off.renderer->graph().pass_names();
    EXPECT_EQ(index_of(names, "skin_shadows"), names.size());
    EXPECT_EQ(index_of(names, "density"), names.size());

    FrameRun on(scene_path("small.json"), {"resolution=64,64", kEffect});
    names = on.renderer->graph().pass_names();
    size_t density = index_of(names, "density"), skin = index_of(names, "skin_shadows");
    ASSERT_LT(skin, names.size());
    ASSERT_LT(density, names.size());
    EXPECT_LT(index_of(names, "mesh_raster"), skin);  // it reads mesh_vis
    EXPECT_LT(density, skin);
    EXPECT_LT(skin, index_of(names, "mesh_shade"));
    EXPECT_LT(index_of(names, "mesh_shade"), index_of(names, "raster"));  // raster reads mesh_depth
    EXPECT_EQ(test::data_order_violation(on.renderer->graph()), "");
    EXPECT_EQ(std::count(names.begin(), names.end(), "density"), 1);
    // Every pass that ran was timed.
    auto times = on.renderer->run_frame(0);
    ASSERT_EQ(times.size(), names.size());
}

TEST(SkinShadows, HairDarkensTheHeadNeverBrightens) {
    FrameRun off(scene_path("small.json"), {kRes});
    FrameRun on(scene_path("small.json"), {kRes, kEffect});
    auto a = off.get<glm::vec4>("mesh_color"), b = on.get<glm::vec4>("mesh_color");
    ASSERT_EQ(a.size(), b.size());
    double sum_a = 0, sum_b = 0;
    int head = 0, darker = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].w, b[i].w) << "pixel " << i;  // same coverage
        if (a[i].w < 0.5f) {
            EXPECT_EQ(a[i], b[i]) << "background pixel " << i;
            continue;
        }
        ++head;
        for (int c = 0; c < 3; ++c) {
            ASSERT_TRUE(std::isfinite(b[i][c])) << "pixel " << i;
            ASSERT_GE(b[i][c], 0.f);
            // One float rounding of slack: NVIDIA's compiler rounds the two shader variants
            // differently (1 ulp seen on an H100); lavapipe matches exactly.
            ASSERT_LE(b[i][c], a[i][c] * (1.f + 1e-6f)) << "pixel " << i << " channel " << c << " got brighter";
        }
        sum_a += luminance(a[i]);
        sum_b += luminance(b[i]);
        if (luminance(b[i]) < 0.9f * luminance(a[i])) ++darker;
    }
    ASSERT_GT(head, 500);
    // small.json's 2048 thin strands are sparse: the scalp under the roots darkens most.
    EXPECT_LT(sum_b, 0.99 * sum_a) << "the hair should shadow the head on average";
    EXPECT_GT(darker, 100) << "some head pixels should be clearly shadowed";
    EXPECT_GT(sum_b, 0.5 * sum_a) << "sparse hair cannot black the head out";

    // The final image: hair shading is untouched, so no pixel gets brighter either.
    Image ia = off.renderer->read_image(), ib = on.renderer->read_image();
    for (size_t i = 0; i < ia.data.size(); ++i) {
        ASSERT_TRUE(std::isfinite(ib.data[i]));
        ASSERT_LE(ib.data[i], ia.data[i] * (1.f + 1e-5f) + 1e-7f) << "value " << i;
    }

    // The factors: in [0, 1], the key light shadowed somewhere, the unshadowed point light
    // (lights[1], shadows:false) and the environment's directions (AO instead) exactly 1.
    auto f = download_skin_shadows(*on.ctx, on.renderer->resources(), on.renderer->setup());
    ASSERT_EQ(f.lights, 1u + 1u + shader::ENV_DIRECTIONS);
    int shadowed = 0;
    for (size_t i = 0; i < f.ao.size(); ++i) {
        for (uint32_t l = 0; l < f.lights; ++l) {
            float v = f.light[i * f.lights + l];
            ASSERT_TRUE(v >= 0.f && v <= 1.f);
            if (l >= 1) ASSERT_EQ(v, 1.f) << "pixel " << i << " light " << l << " is not shadow-casting here";
        }
        ASSERT_TRUE(f.ao[i] >= 0.f && f.ao[i] <= 1.f && f.so[i] >= 0.f && f.so[i] <= 1.f);
        if (a[i].w > 0.5f && f.light[i * f.lights] < 0.9f) ++shadowed;
    }
    EXPECT_GT(shadowed, 50);
}

TEST(SkinShadows, DenseHairCastsDeepShadows) {
    // Eight times the strands: the key light's factor drops below one half on the head.
    const std::string dense = "grooms[0].procedural.strands=16384";
    FrameRun run(scene_path("small.json"), {"resolution=64,64", dense, kEffect});
    auto f = download_skin_shadows(*run.ctx, run.renderer->resources(), run.renderer->setup());
    auto mesh = run.get<glm::vec4>("mesh_color");
    int deep = 0;
    for (size_t i = 0; i < f.ao.size(); ++i)
        if (mesh[i].w > 0.5f && f.light[i * f.lights] < 0.5f) ++deep;
    EXPECT_GT(deep, 20);
}

TEST(SkinShadows, ShadowlessLightsAreUnchanged) {
    // One directional light and the environment, both shadows:false: the effect runs but
    // must not change a single bit of any mesh pixel (nor of the image).
    std::string lights =
        "lights=[{\"type\":\"directional\",\"direction\":[-0.4,-0.6,-0.7],\"color\":[1,1,1],\"intensity\":3,"
        "\"shadows\":false},{\"type\":\"environment\",\"color\":[0.4,0.45,0.5],\"intensity\":1,\"shadows\":false}]";
    FrameRun off(scene_path("small.json"), {kRes, lights});
    FrameRun on(scene_path("small.json"), {kRes, lights, kEffect});
    auto a = off.get<glm::vec4>("mesh_color"), b = on.get<glm::vec4>("mesh_color");
    ASSERT_EQ(a.size(), b.size());
    // Bit-exact on lavapipe; NVIDIA's compiler may round the shader variant with the effect
    // 1 ulp differently (seen on an H100), so allow that much and no more.
    auto near = [](float x, float y) { return std::abs(x - y) <= 1e-6f * std::max(std::abs(x), std::abs(y)); };
    for (size_t i = 0; i < a.size(); ++i)
        for (int c = 0; c < 4; ++c) ASSERT_TRUE(near(a[i][c], b[i][c])) << "pixel " << i << " channel " << c;
    Image ia = off.renderer->read_image(), ib = on.renderer->read_image();
    ASSERT_EQ(ia.data.size(), ib.data.size());
    for (size_t i = 0; i < ia.data.size(); ++i) ASSERT_TRUE(near(ia.data[i], ib.data[i])) << "value " << i;
    auto f = download_skin_shadows(*on.ctx, on.renderer->resources(), on.renderer->setup());
    for (float v : f.light) ASSERT_EQ(v, 1.f);
}

TEST(SkinShadows, ReusesTheMethodsDensityGrid) {
    // volume-raymarch builds the same grid (128 voxels along the longest axis): its density
    // pass runs once, ahead of skin_shadows, and the factors equal those from our own grid.
    FrameRun own(scene_path("small.json"), {"resolution=96,96", kEffect});
    FrameRun shared(scene_path("small.json"), {"resolution=96,96", kEffect}, {}, "volume-raymarch");
    auto names = shared.renderer->graph().pass_names();
    EXPECT_EQ(std::count(names.begin(), names.end(), "density"), 1);
    EXPECT_LT(index_of(names, "density"), index_of(names, "skin_shadows"));
    EXPECT_LT(index_of(names, "vertex_list"), index_of(names, "volume_raymarch"));
    EXPECT_EQ(test::data_order_violation(shared.renderer->graph()), "");
    bool owns = false;
    for (auto& e : shared.renderer->graph().effects())
        if (auto* s = dynamic_cast<SkinShadowsEffect*>(e.get())) owns = s->owns_grid();
    EXPECT_FALSE(owns);
    // Ours was offered and dropped: the method created the volume last (shared producers).
    EXPECT_EQ(shared.renderer->graph().dropped(),
              std::vector<std::string>{"density (effect:skin-shadows: shared producer)"});
    for (auto& e : own.renderer->graph().effects())
        if (auto* s = dynamic_cast<SkinShadowsEffect*>(e.get())) EXPECT_TRUE(s->owns_grid());
    EXPECT_TRUE(own.renderer->graph().dropped().empty());
    EXPECT_EQ(own.get<uint32_t>("skin_shadow"), shared.get<uint32_t>("skin_shadow"));
    EXPECT_EQ(own.get<float>("density"), shared.get<float>("density"));
    // Without the effect the method's density pass is there, after what it reads.
    FrameRun plain(scene_path("small.json"), {"resolution=32,32"}, {}, "volume-raymarch");
    names = plain.renderer->graph().pass_names();
    EXPECT_LT(index_of(names, "density"), index_of(names, "volume_raymarch"));
    EXPECT_EQ(index_of(names, "skin_shadows"), names.size());
    EXPECT_EQ(test::data_order_violation(plain.renderer->graph()), "");
}

TEST(SkinShadows, AmbientOcclusionFollowsItsParameters) {
    // The parameters as a scene sets them (the `skin_shadows` section).
    auto mean_ao = [](const std::string& set) {
        FrameRun run(scene_path("small.json"), {"resolution=64,64", kEffect, set});
        auto f = download_skin_shadows(*run.ctx, run.renderer->resources(), run.renderer->setup());
        auto mesh = run.get<glm::vec4>("mesh_color");
        double sum = 0;
        int n = 0;
        for (size_t i = 0; i < f.ao.size(); ++i)
            if (mesh[i].w > 0.5f) sum += f.ao[i], ++n;
        return sum / std::max(n, 1);
    };
    EXPECT_EQ(mean_ao("skin_shadows.ao_directions=0"), 1.0);
    double near_ao = mean_ao("skin_shadows.ao_distance=0.01"), far_ao = mean_ao("skin_shadows.ao_distance=0.08");
    EXPECT_LT(near_ao, 1.0);
    EXPECT_LT(far_ao, near_ao - 0.02) << "longer AO rays cross more hair";
}

TEST(SkinShadows, BadParametersNameTheScene) {
    // The scene's `skin_shadows` section is checked by its table (pipeline/core/effect_params.cpp).
    try {
        load_scene(scene_path("small.json"), {"resolution=32,32", kEffect, "skin_shadows.ao_distance=-1"});
        FAIL() << "expected an error";
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("small.json"), std::string::npos) << m;
        EXPECT_NE(m.find("skin_shadows.ao_distance"), std::string::npos) << m;
    }
}

TEST(SkinShadows, DebugImageShowsShadowAoAndSo) {
    FrameRun run(scene_path("small.json"), {kRes, kEffect});
    auto f = download_skin_shadows(*run.ctx, run.renderer->resources(), run.renderer->setup());
    Image img = skin_shadow_debug_image(f, 0);
    ASSERT_EQ(img.width, 3 * 128);
    auto mesh = run.get<glm::vec4>("mesh_color");
    double so_sum = 0, ao_sum = 0;
    int n = 0;
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x) {
            size_t i = size_t(y) * 128 + x;
            EXPECT_EQ(img.at(x, y, 0), f.light[i * f.lights]);
            if (mesh[i].w < 0.5f) {
                // Background: nothing to shadow.
                for (int panel = 0; panel < 3; ++panel) EXPECT_EQ(img.at(x + 128 * panel, y, 1), 1.f);
                continue;
            }
            ++n;
            ao_sum += img.at(x + 128, y, 0);
            so_sum += img.at(x + 256, y, 2);
        }
    ASSERT_GT(n, 500);
    EXPECT_LT(ao_sum / n, 0.98);
    EXPECT_LT(so_sum / n, 0.98);  // reflections towards the hair are occluded
    EXPECT_GT(so_sum / n, 0.05);
    auto file = std::filesystem::path(::testing::TempDir()) / "skin_shadows_debug.png";
    write_png_display(file, img);
    EXPECT_TRUE(std::filesystem::exists(file));
    EXPECT_THROW(skin_shadow_debug_image(f, f.lights), Error);
}
