// The first complete frame on lavapipe (validation on): finite, plausible, and the
// background is exactly the environment.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "frame_fixture.h"
#include "pipeline/core/error.h"
#include "shared/atlas_math.h"
#include "graph_order.h"

using namespace strandlab;
using strandlab::test::FrameRun;
using strandlab::test::scene_path;

TEST(Frame, SmallSceneIsFiniteAndPlausible) {
    FrameRun run(scene_path("small.json"), {"resolution=128,128"});
    Image img = run.renderer->read_image();
    ASSERT_EQ(img.width, 128);
    auto mesh_color = run.get<glm::vec4>("mesh_color");
    auto models = run.get<shader::ModelAtlasGpu>("model_atlas");
    auto atlas = run.get<uint32_t>("atlas");
    uint32_t ap = run.renderer->setup().atlas_pixels;
    glm::vec3 env(0.4f, 0.45f, 0.5f);
    int background = 0, hair = 0, head = 0;
    for (size_t i = 0; i < img.pixel_count(); ++i) {
        glm::vec3 c(img.data[i * 3], img.data[i * 3 + 1], img.data[i * 3 + 2]);
        ASSERT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z)) << "pixel " << i;
        ASSERT_GE(glm::min(c.x, glm::min(c.y, c.z)), 0.f);
        if (mesh_color[i].w > 0.5f) ++head;
    }
    // Hair pixels: covered in the atlas. Background pixels: no mesh, no hair -> exactly env.
    const auto& m = models[0];
    ASSERT_EQ(m.atlas.z, 1u);
    for (uint32_t y = 0; y < 128; ++y)
        for (uint32_t x = 0; x < 128; ++x) {
            size_t i = size_t(y) * 128 + x;
            glm::uvec2 t(x / shader::ATLAS_TILE, y / shader::ATLAS_TILE);
            bool in_rect = t.x >= m.tile_rect.x && t.y >= m.tile_rect.y && t.x < m.tile_rect.x + m.tile_rect.z &&
                           t.y < m.tile_rect.y + m.tile_rect.w;
            bool covered = in_rect && atlas[3 * ap + shader::atlas_index(m.tile_rect, m.atlas.x, {x, y})] > 0;
            if (covered) ++hair;
            if (!covered && mesh_color[i].w < 0.5f) {
                ++background;
                EXPECT_EQ(img.data[i * 3], env.x);
                EXPECT_EQ(img.data[i * 3 + 2], env.z);
            }
        }
    EXPECT_GT(hair, 500);
    EXPECT_GT(head, 500);
    EXPECT_GT(background, 2000);
}

TEST(Frame, StaticSceneRunsOnlyTheFramePasses) {
    FrameRun run(scene_path("small.json"), {"resolution=64,64"});
    // In waves of passes that depend on nothing later (PassGraph::compile), by name inside one.
    std::vector<std::string> expected{"clear", "transform", "atlas_alloc", "mesh_raster", "mesh_shade",
                                      "vertex_list", "raster", "shade", "compose"};
    EXPECT_EQ(run.renderer->graph().pass_names(), expected);
    EXPECT_EQ(test::data_order_violation(run.renderer->graph()), "");
    auto times = run.renderer->run_frame(0);
    ASSERT_EQ(times.size(), expected.size());
    for (size_t i = 0; i < times.size(); ++i) {
        EXPECT_EQ(times[i].name, expected[i]);
        EXPECT_GE(times[i].ms, 0.0);
    }
    // The graph derived barriers between dependent passes (not one per pass pair blindly).
    EXPECT_GT(run.renderer->graph().barriers(), 2);
    EXPECT_LT(run.renderer->graph().barriers(), int(expected.size()));
    // Untimed, the frame records the same hazard barriers and measures itself as a whole.
    const int timed_barriers = run.renderer->graph().barriers();
    EXPECT_GT(run.renderer->run_frame_untimed(0), 0.0);
    EXPECT_EQ(run.renderer->graph().barriers(), timed_barriers);
}

TEST(Frame, EveryKnownEffectIsImplementedAndUnknownOnesAreRefused) {
    auto impl = registered_effects();
    for (auto& e : known_effects())
        EXPECT_NE(std::find(impl.begin(), impl.end(), e), impl.end()) << "no implementation of effect " << e;
    // And the other way: every implementation a scene may list is known to the parser (only
    // `culling`, which the culling effects require, is internal).
    for (auto& e : impl)
        if (e != "culling")
            EXPECT_NE(std::find(known_effects().begin(), known_effects().end(), e), known_effects().end()) << e;
    try {
        load_scene(scene_path("small.json"), {"effects=[\"fur-physics\"]"});
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("fur-physics"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("small.json"), std::string::npos);
    }
}

TEST(Frame, UnknownMethodAndParameterAreErrors) {
    EXPECT_THROW(create_method("no-such-method"), Error);
    auto m = create_method("unshadowed");
    EXPECT_THROW(m->configure({{"steps", 3}}), Error);
}

TEST(Frame, MicrometreSceneRendersLikeItsUnitCopy) {
    // The whole small scene scaled by 1e-6 (mesh, camera, fibre radius, the point light's
    // position, and its intensity by 1e-12 so that its irradiance stays): the same image.
    // transform and mesh_raster once dropped every vertex with clip w below 1e-6, i.e. all of
    // a scene a micrometre across: the frame was only background.
    const double k = 1e-6;
    nlohmann::json s = nlohmann::json::parse(std::ifstream(scene_path("small.json")));
    s["resolution"] = {64, 64};
    auto scale3 = [&](nlohmann::json& v) { v = {v[0].get<double>() * k, v[1].get<double>() * k, v[2].get<double>() * k}; };
    scale3(s["meshes"][0]["transform"]["translate"]);
    s["meshes"][0]["transform"]["scale"] = k;
    for (const char* key : {"position", "target"}) scale3(s["camera"][key]);
    for (const char* key : {"near", "far"}) s["camera"][key] = s["camera"][key].get<double>() * k;
    s["grooms"][0]["material"]["radius"] = s["grooms"][0]["material"]["radius"].get<double>() * k;
    for (auto& l : s["lights"])
        if (l.contains("position")) {
            scale3(l["position"]);
            l["intensity"] = l["intensity"].get<double>() * k * k;
        }
    const auto file = std::filesystem::temp_directory_path() / ("strandlab_micro_" + std::to_string(::getpid()) + ".json");
    std::ofstream(file) << s.dump();
    FrameRun micro(file.string(), {});
    std::filesystem::remove(file);
    FrameRun unit(scene_path("small.json"), {"resolution=64,64"});
    const Image a = micro.renderer->read_image(), b = unit.renderer->read_image();
    ASSERT_EQ(a.data.size(), b.data.size());
    double max_diff = 0;
    for (size_t i = 0; i < a.data.size(); ++i) max_diff = std::max(max_diff, double(std::abs(a.data[i] - b.data[i])));
    // Float rounding of the camera and projection at 1e-6 m moves a few fixed-point positions
    // (0.008 seen; 0.56 when the frame was only background).
    EXPECT_LT(max_diff, 0.02) << "largest pixel difference";
}
